#pragma once

#include <Eigen/Core>

#include "common/geometry/diff_drive.h"

namespace swarm::estimation {

// Encoder increments over one step: wheel rotation [rad], signed, positive drives forward.
struct WheelOdometry {
  double left_rad;
  double right_rad;
};

// Body velocities held over one step: forward v [m/s], yaw rate w [rad/s, CCW], for dt [s]
// (> 0). What a robot without encoders reports, e.g. the commanded velocities of a log.
struct VelocityOdometry {
  double v_mps = 0;
  double w_radps = 0;
  double dt_s = 0;
};

// Noise of velocity odometry. The velocity errors are modelled as white noise of the given
// spectral densities, so the step's travel d = v dt and turn a = w dt get variances that grow
// with dt (and not dt^2): the same Q over a second whatever the odometry's rate.
//   sigma_v = v_fraction * |v| + v_floor           [m/s per sqrt(Hz)]: var(d) = sigma_v^2 dt
//   sigma_w = w_fraction * |w| + w_per_v * |v| + w_floor  [rad/s per sqrt(Hz)]: var(a) = sigma_w^2 dt
// The floors give a robot told to stand still some uncertainty (a command is not a measurement).
// v_gain, w_gain: the calibrated ratio of true to reported velocity (1: taken as is); the mean
// integrates v_gain v and w_gain w. Every field finite; gains > 0, the rest >= 0.
struct VelocityNoiseOptions {
  double v_fraction = 0.1;
  double v_floor = 0.005;
  double w_fraction = 0.1;
  double w_per_v = 0.0;
  double w_floor = 0.005;
  double v_gain = 1.0;
  double w_gain = 1.0;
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
  // d f / d (left_m, right_m), wheel ground travel [m]; for velocity odometry d f / d (d, a),
  // the step's travel [m] and turn [rad].
  Eigen::Matrix<double, 3, 2> G;
  Eigen::Matrix3d Q;              // process noise added this step
  // d f / d (b_left, b_right): the wheels' scale errors, ground travel = travel_m * (1 + b).
  // G diag(travel_m); what a filter with wheel-scale states propagates them with. Zero for
  // velocity odometry: its error does not come from the wheels' scale.
  Eigen::Matrix<double, 3, 2> B = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Vector2d travel_m = Eigen::Vector2d::Zero();  // (left, right) travel the encoders read
};

// Propagates `x` by the wheel increments `u` along an exact arc: ground travel = wheel_radius_m *
// rad * (1 + wheel_scale_error), the last a filter's estimate of the wheels' scale errors (zero
// when it has none). `noise` fields must be finite and non-negative.
MotionPrediction PredictMotion(const Pose2& x, const WheelOdometry& u,
                               const DiffDriveGeometry& geometry, const MotionNoiseOptions& noise,
                               const Eigen::Vector2d& wheel_scale_error = Eigen::Vector2d::Zero());

// Propagates `x` by the velocities `u` along an exact arc: travel d = v_gain v dt, turn
// a = w_gain w dt, Q = G diag(var(d), var(a)) G^T from `noise` (see VelocityNoiseOptions).
// `u.dt_s` > 0 and finite, `u`'s velocities finite; `noise` as documented there.
MotionPrediction PredictVelocityMotion(const Pose2& x, const VelocityOdometry& u,
                                       const VelocityNoiseOptions& noise);

}  // namespace swarm::estimation
