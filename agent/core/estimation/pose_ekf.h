#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <span>

#include "agent/core/estimation/measurement.h"
#include "agent/core/estimation/motion_model.h"
#include "agent/core/estimation/stacked_update.h"
#include "agent/core/estimation/wheel_scale.h"
#include "common/geometry/diff_drive.h"

namespace swarm::estimation {

// How split CI groups a step's peer measurements and what it assumes of their correlation
// with us. The defaults are split CI per measurement, safe whatever the correlation.
struct CiOptions {
  // Fuse the measurements carrying one peer estimate (Measurement::shared_source) jointly,
  // one omega; otherwise one update, one omega per measurement.
  bool joint_per_source = false;
  // One split-CI update, one omega, for all of a step's peer measurements (the greedy step's
  // stacked correction): our prior is discounted once per step, not once per measurement.
  // Different peers' estimates are then taken as uncorrelated with each other (each may still
  // be correlated with ours in any way); two routes of one estimate keep their correlation.
  // Overrides joint_per_source.
  bool one_weight_per_step = false;
  // rho in [0, 1]: an assumed bound on the correlation between our error and a measurement's
  // shared part (the spectral norm of P^-1/2 C R_shared^-T/2, C their cross-covariance).
  // The cross terms of the update's error are then bounded by rho (eps A P A^T + K R_s K^T /
  // eps), so the prior is inflated by 1 + rho eps and R_shared by 1 + rho / eps, eps > 0 chosen
  // like omega (eps = (1 - omega) / omega). 1 is split CI itself (P / omega, R_s / (1 - omega)),
  // consistent whatever the correlation; 0 is the naive update. Below 1 it is only consistent
  // while the bound holds: an assumption about the swarm, not something the filter knows.
  double correlation_bound = 1.0;
};

// The filter's full covariance, (x, y, theta, b_left, b_right): the pose, and the wheel-scale
// states (zero when the filter has none).
using AugmentedCovariance = Eigen::Matrix<double, 5, 5>;

// Extended Kalman filter on the planar pose (x [m], y [m], theta [rad]).
//
// With `wheel_scale_sigma` > 0 and WheelScaleStates::kConsider it also carries the two Schmidt
// consider states of its
// JointPoseEkf counterpart: the left and right wheel-scale errors b (ground travel = encoder
// travel * (1 + b), b ~ N(0, sigma^2), constant). They are never estimated (zero gain rows,
// mean 0), so the pose estimate and the 3x3 covariance() stay what peers need; but their
// cross-covariance C with the pose is propagated and updated, so P covers the bias and the
// gains know that the odometry error is correlated over time. Split CI inflates only the pose
// block: the shared part of a peer measurement is taken as uncorrelated with our wheels. That
// is an assumption, not a bound: a peer's estimate holds our past pose error, which is
// correlated with b once we drive, so C and P_b may come out tighter than a rigorous bound
// (which inflates the whole 5x5, and measured more conservative still).
//
// With WheelScaleStates::kEstimate the same two states are estimated instead: they get their
// gain rows (b += K_b nu, the 5x5 Joseph form) and the odometry is integrated with the
// estimate; split CI still inflates only the pose block, on the same assumption. The heading
// observes b_right - b_left while driving and both while turning; fixes and peers the rest.
class PoseEkf {
 public:
  // `P0` must be symmetric positive definite, `x0` finite, `wheel_scale_sigma` >= 0: the
  // states' prior (1 sigma). With 0 or kNone the filter has no wheel-scale states.
  PoseEkf(const Pose2& x0, const Eigen::Matrix3d& P0, double wheel_scale_sigma = 0.0,
          WheelScaleStates scale_states = WheelScaleStates::kConsider);

  // x = f(x, u), P = F P F^T + Q; with wheel-scale states also P += F C B^T + B C^T F^T +
  // B P_b B^T and C = F C + B P_b. `prediction` must be computed from state() and, for
  // estimated states, with wheel_scale() as PredictMotion's `wheel_scale_error`.
  void Predict(const MotionPrediction& prediction);
  // The same with velocity odometry (PredictVelocityMotion from state(); its preconditions).
  // Wheel-scale states, if any, are carried unchanged: velocities do not come from the wheels.
  void Predict(const VelocityOdometry& odometry, const VelocityNoiseOptions& noise);

  // The Kalman correction, taking every measurement's R as independent of our estimate
  // (R_shared ignored): fuses every valid, gate-passing measurement of `measurements` in one
  // stacked update, all linearised at the same prior. Bad measurements are counted, never
  // fused. `gate_probability` in (0, 1]; 1 disables gating.
  CorrectionReport Correct(std::span<const Measurement> measurements,
                           double gate_probability = 0.99);

  // Split covariance intersection for measurements whose shared part R_shared may be
  // correlated with our estimate in an unknown way (a peer's estimate that may already hold
  // our own information), while R - R_shared is independent sensor noise: fuses
  // omega P^-1 + H^T (R - R_shared + R_shared / (1 - omega))^-1 H, omega in (0, 1) minimising
  // the trace of the result (with options.correlation_bound < 1, the bounded inflation
  // CiOptions describes). Consistent whatever the correlation. By default one update per
  // measurement (or per source, or one for the batch, see CiOptions), those with the largest
  // shared uncertainty first, so that the cleanest evidence (a beacon's) is fused last and not
  // discounted by the updates after it. Each measurement is gated on its own as in Correct();
  // a split that is not one (R_shared not within R) or a malformed shared source is refused
  // as invalid, as is every measurement when correlation_bound is outside [0, 1].
  CorrectionReport CorrectBySplitCi(std::span<const Measurement> measurements,
                                    double gate_probability = 0.99,
                                    const CiOptions& options = CiOptions());

  const Pose2& state() const { return x_; }
  const Eigen::Matrix3d& covariance() const { return P_; }
  WheelScaleStates wheel_scale_states() const { return scale_states_; }
  // The estimate of (b_left, b_right); zero unless they are estimated.
  const Eigen::Vector2d& wheel_scale() const { return b_; }
  // Cross-covariance of the pose with (b_left, b_right); zero without wheel-scale states.
  const Eigen::Matrix<double, 3, 2>& pose_scale_covariance() const { return C_; }
  AugmentedCovariance augmented_covariance() const;

  // Same preconditions as the constructor. The pose is then taken as uncorrelated with the
  // wheel-scale states, whose estimate and covariance stay.
  void Reset(const Pose2& x, const Eigen::Matrix3d& P);
  // Back to a state saved with state(), wheel_scale() and augmented_covariance() (a replay):
  // exact, the wheel-scale states' part included.
  void Restore(const Pose2& x, const AugmentedCovariance& P,
               const Eigen::Vector2d& wheel_scale = Eigen::Vector2d::Zero());

 private:
  // One split-CI update for all of `group` with correlation bound `rho` in [0, 1]; rows of
  // one shared source are fused with their cross-correlation.
  CorrectionReport SplitCovarianceIntersection(std::span<const Measurement> group,
                                               double gate_probability, double rho);
  // The wheel-scale states' gain C^T H^T S^-1 (2 x m) for an innovation covariance S; zero
  // unless they are estimated.
  Eigen::MatrixXd ScaleGain(const Eigen::LLT<Eigen::MatrixXd>& S, const Eigen::MatrixXd& H) const;
  // x += K nu (b += K_b nu when estimated) and the Joseph form from the pose prior `P_prior`
  // (CI-inflated or not; with wheel-scale states over (pose, b), C and P_b as they are) and
  // `R`, the noise `gain` was computed with.
  void ApplyUpdate(const StackedUpdate& update, const KalmanGain& gain, const Eigen::MatrixXd& R,
                   const Eigen::Matrix3d& P_prior);

  Pose2 x_;
  Eigen::Matrix3d P_;
  WheelScaleStates scale_states_ = WheelScaleStates::kNone;
  Eigen::Vector2d b_ = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 3, 2> C_ = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Matrix2d P_scale_ = Eigen::Matrix2d::Zero();  // covariance of b (the prior if considered)
};

}  // namespace swarm::estimation
