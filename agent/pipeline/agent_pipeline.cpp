#include "agent/pipeline/agent_pipeline.h"

#include <algorithm>
#include <cmath>

namespace swarm::agent {

AgentPipeline::AgentPipeline(const PipelineOptions& options, const Pose2& start_pose,
                             const Eigen::Matrix3d& start_covariance)
    : options_(options),
      ekf_(start_pose, start_covariance, options.wheel_scale_sigma, options.wheel_scale_states),
      mapper_(options.grid, options.mapper) {}

void AgentPipeline::Count(const estimation::CorrectionReport& report, bool peer) {
  totals_.fused += report.fused;
  totals_.gated += report.gated;
  totals_.rejected += report.rejected_invalid;
  if (peer) {
    totals_.peer_fused += report.fused;
    totals_.peer_gated += report.gated;
  }
}

estimation::CorrectionReport AgentPipeline::FusePeerItems(const std::vector<PeerItem>& items) {
  measurements_.clear();
  const Pose2 own = ekf_.state();
  for (const PeerItem& item : items) {
    measurements_.push_back(
        item.we_are_target
            ? estimation::MakeTargetSideMeasurement(item.sighting, own, "peer_saw_us")
            : estimation::MakeDetectorSideMeasurement(item.sighting, own, "we_saw_peer"));
  }
  if (options_.mode == Mode::kGreedyNaive) {
    return ekf_.Correct(measurements_, options_.gate_probability);
  }
  // Covariance intersection: each peer measurement may share information with us (and with
  // the others) in a way nobody tracks.
  return ekf_.CorrectBySplitCi(measurements_, options_.gate_probability, options_.ci);
}

void AgentPipeline::FuseEntry(HistoryEntry& entry) {
  if (entry.peer_items.empty()) return;
  const estimation::CorrectionReport report = FusePeerItems(entry.peer_items);
  // A replay fuses the old items of an entry again: the totals count each measurement once.
  estimation::CorrectionReport fresh;
  fresh.fused = std::max(0, report.fused - entry.peer_counted.fused);
  fresh.gated = std::max(0, report.gated - entry.peer_counted.gated);
  fresh.rejected_invalid = std::max(0, report.rejected_invalid - entry.peer_counted.rejected_invalid);
  Count(fresh, true);
  entry.peer_counted.fused = std::max(entry.peer_counted.fused, report.fused);
  entry.peer_counted.gated = std::max(entry.peer_counted.gated, report.gated);
  entry.peer_counted.rejected_invalid =
      std::max(entry.peer_counted.rejected_invalid, report.rejected_invalid);
}

estimation::CorrectionReport AgentPipeline::OwnStep(
    const estimation::WheelOdometry& odometry, double imu_yaw_rad,
    const std::optional<Eigen::Vector2d>& peer_fix_xy_m, double peer_fix_sigma_m) {
  estimation::CorrectionReport odometry_report;
  if (std::isfinite(odometry.left_rad) && std::isfinite(odometry.right_rad)) {
    ekf_.Predict(estimation::PredictMotion(ekf_.state(), odometry, options_.geometry,
                                           options_.motion_noise, ekf_.wheel_scale()));
  } else {
    odometry_report.rejected_invalid = 1;  // hold the state rather than poison it
  }

  measurements_.clear();
  if (options_.mode != Mode::kOdometry) {
    measurements_.push_back(estimation::MakeHeadingMeasurement(imu_yaw_rad, options_.imu_sigma_rad));
  }
  if (IsGreedy(options_.mode) && peer_fix_xy_m) {
    const double variance = peer_fix_sigma_m * peer_fix_sigma_m;
    measurements_.push_back(estimation::MakePositionFix(
        *peer_fix_xy_m, Eigen::Matrix2d::Identity() * variance, "peer_fix"));
  }
  estimation::CorrectionReport report = ekf_.Correct(measurements_, options_.gate_probability);
  report.rejected_invalid += odometry_report.rejected_invalid;
  return report;
}

std::optional<size_t> AgentPipeline::Find(int64_t step) const {
  for (size_t i = 0; i < history_.size(); ++i) {
    if (history_[i].step == step) return i;
  }
  return std::nullopt;
}

void AgentPipeline::SaveFilterState(HistoryEntry* entry) const {
  entry->pose = ekf_.state();
  entry->covariance = ekf_.augmented_covariance();
  entry->wheel_scale = ekf_.wheel_scale();
}

void AgentPipeline::Replay(size_t from_index) {
  ++totals_.replays;
  HistoryEntry& first = history_[from_index];
  ekf_.Restore(first.pose, first.covariance, first.wheel_scale);
  for (size_t i = from_index; i < history_.size(); ++i) {
    HistoryEntry& entry = history_[i];
    if (i > from_index) {
      OwnStep(entry.odometry, entry.imu_yaw_rad, entry.peer_fix_xy_m, entry.peer_fix_sigma_m);
      SaveFilterState(&entry);
      ++totals_.replayed_steps;
    }
    FuseEntry(entry);
  }
}

std::vector<LateFate> AgentPipeline::Process(const StepInput& input) {
  std::vector<LateFate> late;
  if (IsGreedy(options_.mode) && !history_.empty()) {
    HistoryEntry& last = history_.back();
    std::optional<size_t> rewind_from;
    for (const PeerGroup& group : input.peer_groups) {
      if (group.step == last.step) {  // on time: the state is still at its stamp
        last.peer_items.insert(last.peer_items.end(), group.items.begin(), group.items.end());
        continue;
      }
      const std::optional<size_t> index = Find(group.step);
      const bool usable = index.has_value() && options_.late_policy != LatePolicy::kDrop;
      for (const PeerItem& item : group.items) late.push_back({item.peer_id, usable});
      if (!usable) continue;
      if (options_.late_policy == LatePolicy::kAsCurrent) {
        last.peer_items.insert(last.peer_items.end(), group.items.begin(), group.items.end());
        continue;
      }
      std::vector<PeerItem>& items = history_[*index].peer_items;
      items.insert(items.end(), group.items.begin(), group.items.end());
      rewind_from = std::min(rewind_from.value_or(*index), *index);
    }
    if (rewind_from) {
      Replay(*rewind_from);
    } else {
      FuseEntry(last);
    }
  }

  Count(OwnStep(input.odometry, input.imu_yaw_rad, input.peer_fix_xy_m, input.peer_fix_sigma_m),
        false);
  if (IsGreedy(options_.mode)) {
    HistoryEntry entry;
    entry.step = input.step;
    SaveFilterState(&entry);
    entry.odometry = input.odometry;
    entry.imu_yaw_rad = input.imu_yaw_rad;
    entry.peer_fix_xy_m = input.peer_fix_xy_m;
    entry.peer_fix_sigma_m = input.peer_fix_sigma_m;
    history_.push_back(std::move(entry));
    while (history_.size() > static_cast<size_t>(std::max(0, options_.history_steps)) + 1) {
      history_.pop_front();
    }
  }

  // The turn rate that suspends mapping comes from the encoders: it is what the robot knows.
  const double turn_rate_rad_s =
      options_.geometry.wheel_radius_m * (input.odometry.right_rad - input.odometry.left_rad) /
      (options_.geometry.wheel_base_m * options_.step_s);
  const auto insert =
      mapper_.Insert(ekf_.state(), turn_rate_rad_s, input.scan, input.peer_positions_m);
  if (insert.outcome == mapping::ScanMapper::Outcome::kInserted) {
    ++totals_.scans_inserted;
  } else {
    ++totals_.scans_skipped_turning;
  }
  return late;
}

}  // namespace swarm::agent
