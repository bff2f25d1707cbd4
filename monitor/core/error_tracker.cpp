#include "monitor/core/error_tracker.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/geometry/angle.h"
#include "monitor/core/rigid_alignment.h"

namespace swarm::monitor {

ErrorTracker::ErrorTracker(double step_s, double sample_rate_hz)
    : step_s_(step_s), sample_rate_hz_(sample_rate_hz) {}

bool ErrorTracker::IsSampled(int64_t step) const {
  if (step <= 0) return step == 0;
  // A tiny epsilon keeps ticks that fall exactly on a step (e.g. 0.8 s = 25 steps) on it.
  constexpr double kEps = 1e-9;
  const auto tick = [&](int64_t k) {
    return static_cast<int64_t>(std::floor(static_cast<double>(k) * step_s_ * sample_rate_hz_ + kEps));
  };
  return tick(step) > tick(step - 1);
}

void ErrorTracker::AddTruth(int robot_id, int64_t step, double time_s, const Pose2& pose) {
  if (!IsSampled(step)) return;
  const auto key = std::make_pair(robot_id, step);
  if (auto it = pending_estimate_.find(key); it != pending_estimate_.end()) {
    Join(robot_id, time_s, pose, it->second);
    pending_estimate_.erase(it);
    return;
  }
  pending_truth_[key] = pose;
}

void ErrorTracker::AddEstimate(int robot_id, int64_t step, double time_s, const Pose2& pose,
                               const Eigen::Matrix3d& covariance, int64_t fused, int64_t gated,
                               int64_t rejected) {
  int64_t& last = last_estimate_step_.try_emplace(robot_id, -1).first->second;
  last = std::max(last, step);
  RobotErrorStats& counters = counters_[robot_id];
  counters.fused = fused;
  counters.gated = gated;
  counters.rejected = rejected;
  if (!IsSampled(step)) return;
  const PendingEstimate estimate{time_s, pose, covariance};
  const auto key = std::make_pair(robot_id, step);
  if (auto it = pending_truth_.find(key); it != pending_truth_.end()) {
    Join(robot_id, time_s, it->second, estimate);
    pending_truth_.erase(it);
    return;
  }
  pending_estimate_[key] = estimate;
}

void ErrorTracker::Join(int robot_id, double time_s, const Pose2& truth,
                        const PendingEstimate& estimate) {
  ErrorRow row;
  row.time_s = time_s;
  row.robot_id = robot_id;
  row.truth = truth;
  row.estimate = estimate.pose;
  Eigen::Vector3d error = estimate.pose - truth;
  error[kTheta] = WrapAngle(error[kTheta]);
  row.position_error_m = error.head<2>().norm();
  row.heading_error_rad = error[kTheta];
  row.covariance_trace = estimate.covariance.trace();
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(estimate.covariance);
  row.nees = (ldlt.info() == Eigen::Success && ldlt.isPositive() &&
              ldlt.vectorD().minCoeff() > 0.0)
                 ? error.dot(ldlt.solve(error))
                 : std::numeric_limits<double>::quiet_NaN();
  const Eigen::LDLT<Eigen::Matrix2d> position_ldlt(estimate.covariance.topLeftCorner<2, 2>());
  const Eigen::Vector2d position_error = error.head<2>();
  row.position_nees = (position_ldlt.info() == Eigen::Success && position_ldlt.isPositive() &&
                       position_ldlt.vectorD().minCoeff() > 0.0)
                          ? position_error.dot(position_ldlt.solve(position_error))
                          : std::numeric_limits<double>::quiet_NaN();
  const double heading_variance = estimate.covariance(kTheta, kTheta);
  row.heading_nees = heading_variance > 0.0 ? error[kTheta] * error[kTheta] / heading_variance
                                            : std::numeric_limits<double>::quiet_NaN();
  rows_.push_back(row);
}

namespace {

// n / (1 + 2 sum of autocorrelations), the sum cut where the autocorrelation first drops
// below 0.05 (or at n / 4 lags).
double EffectiveSamples(const std::vector<double>& series) {
  const size_t n = series.size();
  if (n < 4) return static_cast<double>(n);
  double mean = 0.0;
  for (const double v : series) mean += v;
  mean /= static_cast<double>(n);
  double variance = 0.0;
  for (const double v : series) variance += (v - mean) * (v - mean);
  if (variance <= 0.0) return static_cast<double>(n);
  double tau = 1.0;
  for (size_t lag = 1; lag < n / 4; ++lag) {
    double covariance = 0.0;
    for (size_t t = lag; t < n; ++t) covariance += (series[t] - mean) * (series[t - lag] - mean);
    const double rho = covariance / variance;
    if (rho < 0.05) break;
    tau += 2.0 * rho;
  }
  return static_cast<double>(n) / tau;
}

}  // namespace

std::map<int, RobotErrorStats> ErrorTracker::Stats() const {
  std::map<int, RobotErrorStats> stats;
  std::map<int, double> sum_sq_position, sum_sq_heading, sum_nees;
  std::map<int, int> nees_count;
  // Position and heading parts, over the same rows as the full NEES.
  std::map<int, double> sum_position_nees, sum_heading_nees;
  std::map<int, double> last_time;
  std::map<int, std::vector<std::pair<double, double>>> nees_series;  // (time, nees)
  for (const ErrorRow& row : rows_) {
    if (std::isfinite(row.nees)) nees_series[row.robot_id].emplace_back(row.time_s, row.nees);
    RobotErrorStats& s = stats[row.robot_id];
    ++s.samples;
    s.peak_m = std::max(s.peak_m, row.position_error_m);
    sum_sq_position[row.robot_id] += row.position_error_m * row.position_error_m;
    sum_sq_heading[row.robot_id] += row.heading_error_rad * row.heading_error_rad;
    if (std::isfinite(row.nees) && std::isfinite(row.position_nees) &&
        std::isfinite(row.heading_nees)) {
      sum_nees[row.robot_id] += row.nees;
      sum_position_nees[row.robot_id] += row.position_nees;
      sum_heading_nees[row.robot_id] += row.heading_nees;
      ++nees_count[row.robot_id];
    }
    auto [it, inserted] = last_time.try_emplace(row.robot_id, row.time_s);
    if (inserted || row.time_s >= it->second) {
      it->second = row.time_s;
      s.final_m = row.position_error_m;
    }
  }
  // Relative errors: the rows of one sampled step (same time) form one snapshot of the swarm.
  std::map<double, std::vector<const ErrorRow*>> snapshots;
  for (const ErrorRow& row : rows_) snapshots[row.time_s].push_back(&row);
  // Rows arrive in whatever order the robots' estimates did; the fit sums over a snapshot, so
  // a fixed order (by robot) makes the result the same to the bit from run to run.
  const auto by_robot = [](const ErrorRow* a, const ErrorRow* b) {
    return a->robot_id < b->robot_id;
  };
  for (auto& [time, snapshot] : snapshots) {
    std::stable_sort(snapshot.begin(), snapshot.end(), by_robot);
  }
  std::map<int, double> sum_sq_relative;
  for (const auto& [time, snapshot] : snapshots) {
    std::vector<Eigen::Vector2d> estimated, truth;
    for (const ErrorRow* row : snapshot) {
      estimated.push_back(row->estimate.head<2>());
      truth.push_back(row->truth.head<2>());
    }
    const std::optional<Rigid2> alignment = AlignRigid2D(estimated, truth);
    if (!alignment) continue;
    for (size_t i = 0; i < snapshot.size(); ++i) {
      sum_sq_relative[snapshot[i]->robot_id] +=
          (alignment->Apply(estimated[i]) - truth[i]).squaredNorm();
      ++stats[snapshot[i]->robot_id].relative_samples;
    }
  }
  for (const auto& [key, estimate] : pending_estimate_) ++stats[key.first].unscored_samples;
  for (auto& [id, s] : stats) {
    s.relative_rmse_m = s.relative_samples > 0
                            ? std::sqrt(sum_sq_relative[id] / s.relative_samples)
                            : std::numeric_limits<double>::quiet_NaN();
    s.rmse_m = std::sqrt(sum_sq_position[id] / s.samples);
    s.heading_rmse_rad = std::sqrt(sum_sq_heading[id] / s.samples);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.nees_mean = nees_count[id] > 0 ? sum_nees[id] / nees_count[id] : nan;
    s.position_nees_mean = nees_count[id] > 0 ? sum_position_nees[id] / nees_count[id] : nan;
    s.heading_nees_mean = nees_count[id] > 0 ? sum_heading_nees[id] / nees_count[id] : nan;
    auto& series = nees_series[id];
    std::sort(series.begin(), series.end());
    std::vector<double> values;
    for (const auto& [time, nees] : series) values.push_back(nees);
    s.nees_effective_samples = EffectiveSamples(values);
    if (auto it = counters_.find(id); it != counters_.end()) {
      s.fused = it->second.fused;
      s.gated = it->second.gated;
      s.rejected = it->second.rejected;
    }
  }
  return stats;
}

}  // namespace swarm::monitor
