#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "agent/core/estimation/motion_model.h"
#include "agent/core/estimation/stacked_update.h"
#include "agent/core/estimation/wheel_scale.h"
#include "common/geometry/diff_drive.h"

namespace swarm::estimation {

// One observation in the joint (centralized) filter. Robots are addressed by index.
struct JointObservation {
  enum class Kind {
    kHeading,       // z = theta of `robot`                       (1)
    kPositionFix,   // z = (x, y) of `robot`                      (2)
    kRangeBearing,  // z = range, bearing from `robot` to `other` (2)
  };
  Kind kind = Kind::kHeading;
  int robot = 0;
  int other = -1;
  Eigen::VectorXd z;
  Eigen::MatrixXd R;
};

// The centralized reference: one EKF over every robot's pose (3N states), fed every
// measurement with its true cross-correlations, so nothing is counted twice. The accuracy
// ceiling the greedy agents trade against; Eigen in, Eigen out.
//
// The terrain's systematic wheel scale is a bias, not white noise: it makes errors that stay
// correlated for as long as a robot drives, which no white Q can describe at every time scale.
// With `wheel_scale_sigma` > 0 every robot also carries two Schmidt "consider" states, its
// left and right scale errors b (ground travel = encoder travel * (1 + b), b ~ N(0, sigma^2)).
// They are not estimated (their gain rows are zero, so the pose estimate uses the same
// knowledge as the agents), but their cross-covariances with the poses are propagated and
// updated, so P covers the bias's effect. With WheelScaleStates::kEstimate they are estimated
// (full gain), as the agents' own filters can. State layout: 3N poses, then 2N scale errors.
class JointPoseEkf {
 public:
  // One start pose and SPD covariance per robot; `wheel_scale_sigma` >= 0, the scale states'
  // prior (1 sigma). With 0 or kNone there are none, and the caller's Q has to stand in for
  // the bias.
  JointPoseEkf(const std::vector<Pose2>& start_poses,
               const std::vector<Eigen::Matrix3d>& start_covariances,
               double wheel_scale_sigma = 0.0,
               WheelScaleStates scale_states = WheelScaleStates::kConsider);

  // Propagates robot `index` alone (its block and its cross-covariances), with the travel
  // of `prediction` carrying its scale errors. `prediction` must be computed from pose(index)
  // with wheel_scale(index) as PredictMotion's `wheel_scale_error`.
  void Predict(int index, const MotionPrediction& prediction);
  // The same with velocity odometry (PredictVelocityMotion from pose(index); its
  // preconditions). The robot's scale errors, if any, are carried unchanged.
  void Predict(int index, const VelocityOdometry& odometry, const VelocityNoiseOptions& noise);
  // Gates each observation (chi-square at `gate_probability`), stacks the rest, one update.
  CorrectionReport Correct(std::span<const JointObservation> observations,
                           double gate_probability = 0.99);

  int size() const { return static_cast<int>(robots_); }
  Pose2 pose(int index) const { return x_.segment<3>(3 * index); }
  Eigen::Matrix3d covariance(int index) const { return P_.block<3, 3>(3 * index, 3 * index); }
  // Robot `index`'s estimate of its (b_left, b_right); zero unless they are estimated.
  Eigen::Vector2d wheel_scale(int index) const {
    return has_scale_errors() ? x_.segment<2>(scale_at(index)).eval() : Eigen::Vector2d::Zero();
  }

 private:
  // The rows of one observation at the current state (nu = z - h(x), H over all states);
  // nullopt when unusable (bad index or dimension, R not SPD, too close, non-finite).
  std::optional<LinearizedRows> Linearize(const JointObservation& observation) const;

  bool has_scale_errors() const { return scale_states_ != WheelScaleStates::kNone; }
  Eigen::Index scale_at(int index) const { return 3 * robots_ + 2 * index; }

  Eigen::Index robots_ = 0;
  WheelScaleStates scale_states_ = WheelScaleStates::kNone;
  Eigen::VectorXd x_;  // poses, then scale errors (0 when considered, not estimated)
  Eigen::MatrixXd P_;
};

}  // namespace swarm::estimation
