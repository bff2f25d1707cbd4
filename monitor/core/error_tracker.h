#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "common/geometry/diff_drive.h"

namespace swarm::monitor {

// One row of the error log: truth and estimate of one robot at one sampled step.
struct ErrorRow {
  double time_s = 0.0;
  int robot_id = 0;
  Pose2 truth = Pose2::Zero();
  Pose2 estimate = Pose2::Zero();
  double position_error_m = 0.0;
  double heading_error_rad = 0.0;  // wrapped, signed (estimate - truth)
  double covariance_trace = 0.0;
  double nees = 0.0;               // e^T P^-1 e over (x, y, theta); NaN if P is singular
  // The same for the position block alone (2 dof) and the heading alone (1 dof): which part
  // of P is honest, too large or too small.
  double position_nees = 0.0;
  double heading_nees = 0.0;
};

struct RobotErrorStats {
  double peak_m = 0.0;
  double rmse_m = 0.0;
  double final_m = 0.0;
  double heading_rmse_rad = 0.0;
  double nees_mean = 0.0;
  double position_nees_mean = 0.0;  // expected 2 for an honest P
  double heading_nees_mean = 0.0;   // expected 1
  // Samples of a 10 Hz log are far from independent: the effective count n / tau, with tau the
  // integrated autocorrelation time of the NEES series, is what a consistency band may use.
  double nees_effective_samples = 0.0;
  // Position RMSE within the swarm: at every sampled step the estimated swarm is first moved
  // onto the true one by the best rigid 2-D motion (AlignRigid2D), which takes out the common
  // frame that relative measurements cannot observe. NaN with fewer than 2 robots per sample.
  double relative_rmse_m = 0.0;
  int relative_samples = 0;
  int samples = 0;
  // Sampled estimates whose step has no truth (a replayed dataset's Vicon ends early or has
  // gaps): not scored, and not in `samples`.
  int unscored_samples = 0;
  int64_t fused = 0;     // from the robot's last estimate
  int64_t gated = 0;
  int64_t rejected = 0;
};

// Joins ground truth and estimates by (robot, step) and keeps the rows of the steps sampled at
// `sample_rate_hz` (the first step at or after each sampling tick), whatever order they come in.
class ErrorTracker {
 public:
  // `step_s` > 0 and `sample_rate_hz` > 0.
  ErrorTracker(double step_s, double sample_rate_hz);

  bool IsSampled(int64_t step) const;
  void AddTruth(int robot_id, int64_t step, double time_s, const Pose2& pose);
  void AddEstimate(int robot_id, int64_t step, double time_s, const Pose2& pose,
                   const Eigen::Matrix3d& covariance, int64_t fused, int64_t gated,
                   int64_t rejected);

  const std::vector<ErrorRow>& rows() const { return rows_; }
  std::map<int, RobotErrorStats> Stats() const;
  // Last step for which an estimate arrived, per robot.
  const std::map<int, int64_t>& last_estimate_step() const { return last_estimate_step_; }

 private:
  struct PendingEstimate {
    double time_s;
    Pose2 pose;
    Eigen::Matrix3d covariance;
  };
  void Join(int robot_id, double time_s, const Pose2& truth, const PendingEstimate& estimate);

  double step_s_;
  double sample_rate_hz_;
  std::map<std::pair<int, int64_t>, Pose2> pending_truth_;
  std::map<std::pair<int, int64_t>, PendingEstimate> pending_estimate_;
  std::vector<ErrorRow> rows_;
  std::map<int, int64_t> last_estimate_step_;
  std::map<int, RobotErrorStats> counters_;  // fused/gated/rejected from the last estimate
};

}  // namespace swarm::monitor
