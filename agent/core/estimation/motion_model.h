#pragma once

#include <Eigen/Core>

#include "common/geometry/diff_drive.h"

namespace swarm::estimation {

// Encoder increments over one step: wheel rotation [rad], signed, positive drives forward.
struct WheelOdometry {
  double left_rad;
  double right_rad;
};

struct MotionNoiseOptions {
  enum class Model {
    kWheelSlip,  // noise from each wheel's travel: zero motion, (near) zero noise
    kConstant,   // the paper's fixed per-step Q, kept to reproduce its results
  };
  Model model = Model::kWheelSlip;
  // Random per-step slip, as a fraction (1 sigma) of each wheel's travel. >= 0.
  double slip_sigma = 0.02;
  // Per-step white stand-in for the terrain's systematic scale error, common to both wheels
  // (fraction of travel, 1 sigma). A pose-only filter cannot hold a bias; see scenario.proto
  // for how the default is sized. >= 0.
  double scale_sigma = 0.0;
  // Per-wheel variance floor [m^2], keeps Q from being exactly singular. >= 0.
  double floor_variance_m2 = 1e-10;
  // Diagonal of Q per step for kConstant: x [m^2], y [m^2], theta [rad^2].
  Eigen::Vector3d constant_q{0.01, 0.01, 0.005};
};

// One step of the motion model f(x, u) and what the EKF prediction needs of it.
struct MotionPrediction {
  Pose2 mean;                     // f(x, u), theta wrapped
  Eigen::Matrix3d F;              // d f / d x at the prior
  Eigen::Matrix<double, 3, 2> G;  // d f / d (left_m, right_m): wheel ground travel [m]
  Eigen::Matrix3d Q;              // process noise added this step
  // d f / d (b_left, b_right): the wheels' scale errors, ground travel = travel_m * (1 + b).
  // G diag(travel_m); what a filter with wheel-scale states propagates them with.
  Eigen::Matrix<double, 3, 2> B = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Vector2d travel_m = Eigen::Vector2d::Zero();  // (left, right) travel the encoders read
};

// Propagates `x` by the wheel increments `u` along an exact arc: ground travel = wheel_radius_m *
// rad * (1 + wheel_scale_error), the last a filter's estimate of the wheels' scale errors (zero
// when it has none). `noise` fields must be finite and non-negative.
MotionPrediction PredictMotion(const Pose2& x, const WheelOdometry& u,
                               const DiffDriveGeometry& geometry, const MotionNoiseOptions& noise,
                               const Eigen::Vector2d& wheel_scale_error = Eigen::Vector2d::Zero());

}  // namespace swarm::estimation
