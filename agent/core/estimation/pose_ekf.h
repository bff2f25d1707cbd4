#pragma once

#include <Eigen/Core>
#include <span>

#include "agent/core/estimation/measurement.h"
#include "agent/core/estimation/motion_model.h"
#include "common/geometry/diff_drive.h"

namespace swarm::estimation {

// What one Correct() did with its batch.
struct CorrectionReport {
  int fused = 0;             // measurements stacked into the update
  int gated = 0;             // failed the chi-square gate, skipped
  int rejected_invalid = 0;  // non-finite, inconsistent dimensions or R not SPD, skipped
  double nis = 0;            // normalised innovation squared of the stacked update
};

// How split CI may use what it knows of the correlation's structure. Both are consistent
// and less conservative than the defaults, yet measured here to cost position RMSE (see the
// README: the pose-only model misses the terrain's bias, and CI's discount compensates).
struct CiOptions {
  // Fuse the measurements carrying one peer estimate (Measurement::shared_source) jointly,
  // one omega; otherwise one update, one omega per measurement.
  bool joint_per_source = false;
  // Leave independent_covariance() uninflated. Only for a caller that calls MarkShared()
  // whenever its estimate may have reached a peer.
  bool split_own_covariance = false;
};

// Extended Kalman filter on the planar pose (x [m], y [m], theta [rad]).
class PoseEkf {
 public:
  // `P0` must be symmetric positive definite, `x0` finite.
  PoseEkf(const Pose2& x0, const Eigen::Matrix3d& P0);

  // x = f(x, u), P = F P F^T + Q. `prediction` must be computed from state().
  void Predict(const MotionPrediction& prediction);

  // The greedy step: fuses every valid, gate-passing measurement in one stacked update,
  // all linearised at the same prior. Bad measurements are counted, never fused.
  // `gate_probability` in (0, 1]; 1 disables gating.
  CorrectionReport Correct(std::span<const Measurement> measurements,
                           double gate_probability = 0.99);

  // Split covariance intersection with one measurement whose shared part R_shared may be
  // correlated with our estimate in an unknown way (a peer's estimate that may already hold
  // our own information), while R - R_shared is independent sensor noise: fuses
  // omega P^-1 + H^T (R - R_shared + R_shared / (1 - omega))^-1 H, omega in (0, 1) minimising
  // the trace of the result. Consistent whatever the correlation; gated like Correct().
  CorrectionReport CorrectCovarianceIntersection(const Measurement& measurement,
                                                 double gate_probability = 0.99,
                                                 bool split_own_covariance = false);

  // The same for a group of measurements that all carry ONE shared source
  // (Measurement::shared_source, equal for all): one omega for the group, the source's error
  // stacked with its cross-correlations J_i P_o J_j^T, the sensors' noises independent.
  // Each member is gated on its own; members without that source are refused as invalid.
  CorrectionReport CorrectCovarianceIntersection(std::span<const Measurement> group,
                                                 double gate_probability = 0.99,
                                                 bool split_own_covariance = false);

  // A step's peer measurements by split CI, one update per measurement (or per source, see
  // CiOptions), those with the largest shared uncertainty first, so that the cleanest
  // evidence (a beacon's) is fused last and not discounted by the updates after it.
  CorrectionReport CorrectPeersCovarianceIntersection(std::span<const Measurement> measurements,
                                                      double gate_probability = 0.99,
                                                      const CiOptions& options = CiOptions());

  const Pose2& state() const { return x_; }
  const Eigen::Matrix3d& covariance() const { return P_; }

  // Our estimate has been given to others (a peer fused it, or may have): from now on any
  // part of its error may come back inside a peer's, so none of P counts as independent.
  void MarkShared() { P_independent_.setZero(); }
  // The part of P accumulated since the last MarkShared() (process noise, own sensors):
  // independent of every peer's estimate, so split CI need not inflate it.
  const Eigen::Matrix3d& independent_covariance() const { return P_independent_; }

  // Same preconditions as the constructor. Everything is then taken as possibly shared.
  void Reset(const Pose2& x, const Eigen::Matrix3d& P);

 private:
  Pose2 x_;
  Eigen::Matrix3d P_;
  Eigen::Matrix3d P_independent_ = Eigen::Matrix3d::Zero();  // P_i <= P
};

}  // namespace swarm::estimation
