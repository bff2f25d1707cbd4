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

AgentPipeline::OwnReadings AgentPipeline::OwnReadingsOf(const StepInput& input) {
  OwnReadings own;
  own.odometry = input.odometry;
  own.velocity = input.velocity;
  if (input.has_imu) own.imu_yaw_rad = input.imu_yaw_rad;
  own.peer_fix_xy_m = input.peer_fix_xy_m;
  own.peer_fix_sigma_m = input.peer_fix_sigma_m;
  own.landmarks = input.landmarks;
  return own;
}

estimation::CorrectionReport AgentPipeline::OwnStep(const OwnReadings& own) {
  estimation::CorrectionReport refused;
  if (own.velocity) {
    const estimation::VelocityOdometry& u = *own.velocity;
    if (!std::isfinite(u.v_mps) || !std::isfinite(u.w_radps) || !std::isfinite(u.dt_s) ||
        u.dt_s < 0.0) {
      refused.rejected_invalid = 1;  // hold the state rather than poison it
    } else if (u.dt_s > 0.0) {
      ekf_.Predict(u, options_.velocity_noise);
    }
  } else if (std::isfinite(own.odometry.left_rad) && std::isfinite(own.odometry.right_rad)) {
    ekf_.Predict(estimation::PredictMotion(ekf_.state(), own.odometry, options_.geometry,
                                           options_.motion_noise, ekf_.wheel_scale()));
  } else {
    refused.rejected_invalid = 1;  // hold the state rather than poison it
  }

  measurements_.clear();
  if (options_.mode != Mode::kOdometry) {
    if (own.imu_yaw_rad) {
      measurements_.push_back(
          estimation::MakeHeadingMeasurement(*own.imu_yaw_rad, options_.imu_sigma_rad));
    }
    for (const LandmarkReading& reading : own.landmarks) {
      const auto known = options_.landmarks.find(reading.landmark_id);
      if (known == options_.landmarks.end()) {
        ++refused.rejected_invalid;  // not on our map: nothing to measure against
        continue;
      }
      // The survey's error is the landmark's own, independent of our estimate: the whole R
      // (camera noise plus the survey carried through the Jacobian) is fused as independent.
      Eigen::Matrix3d survey = Eigen::Matrix3d::Identity();  // the heading column is zero
      survey.topLeftCorner<2, 2>() = known->second.covariance;
      estimation::Measurement measurement = estimation::MakeDetectorSideMeasurement(
          {reading.range_bearing, options_.landmark_sensor_covariance,
           Pose2(known->second.position_m.x(), known->second.position_m.y(), 0.0), survey},
          ekf_.state(), "landmark");
      measurement.R_shared.resize(0, 0);
      measurement.shared_source.reset();
      measurements_.push_back(std::move(measurement));
    }
  }
  if (IsGreedy(options_.mode) && own.peer_fix_xy_m) {
    const double variance = own.peer_fix_sigma_m * own.peer_fix_sigma_m;
    measurements_.push_back(estimation::MakePositionFix(
        *own.peer_fix_xy_m, Eigen::Matrix2d::Identity() * variance, "peer_fix"));
  }
  estimation::CorrectionReport report = ekf_.Correct(measurements_, options_.gate_probability);
  report.rejected_invalid += refused.rejected_invalid;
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
      OwnStep(entry.own);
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

  OwnReadings own = OwnReadingsOf(input);
  Count(OwnStep(own), false);
  if (IsGreedy(options_.mode)) {
    HistoryEntry entry;
    entry.step = input.step;
    SaveFilterState(&entry);
    entry.own = std::move(own);
    history_.push_back(std::move(entry));
    while (history_.size() > static_cast<size_t>(std::max(0, options_.history_steps)) + 1) {
      history_.pop_front();
    }
  }

  // The turn rate that suspends mapping comes from the odometry: it is what the robot knows.
  const double turn_rate_rad_s =
      input.velocity ? input.velocity->w_radps
                     : options_.geometry.wheel_radius_m *
                           (input.odometry.right_rad - input.odometry.left_rad) /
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
