#include "agent/pipeline/agent_pipeline.h"

#include <cmath>

namespace swarm::agent {

AgentPipeline::AgentPipeline(const PipelineOptions& options, const Pose2& start_pose,
                             const Eigen::Matrix3d& start_covariance)
    : options_(options),
      ekf_(start_pose, start_covariance),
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

void AgentPipeline::FusePeers(const StepInput& input) {
  measurements_.clear();
  const Pose2 own = ekf_.state();
  for (const auto& seen : input.seen_by_peers) {
    measurements_.push_back(estimation::MakeTargetSideMeasurement(seen, own, "peer_saw_us"));
  }
  for (const auto& saw : input.peers_we_saw) {
    measurements_.push_back(estimation::MakeDetectorSideMeasurement(saw, own, "we_saw_peer"));
  }
  if (measurements_.empty()) return;
  if (options_.mode == AgentMode::kGreedyNaive) {
    Count(ekf_.Correct(measurements_, options_.gate_probability), true);
    return;
  }
  // Covariance intersection one peer measurement at a time: each may share information with
  // us (and with the others) in a way nobody tracks.
  Count(ekf_.CorrectPeersCovarianceIntersection(measurements_, options_.gate_probability), true);
}

void AgentPipeline::Process(const StepInput& input) {
  const bool greedy =
      options_.mode == AgentMode::kGreedyNaive || options_.mode == AgentMode::kGreedyCi;
  if (greedy) FusePeers(input);

  if (std::isfinite(input.odometry.left_rad) && std::isfinite(input.odometry.right_rad)) {
    ekf_.Predict(estimation::PredictMotion(ekf_.state(), input.odometry, options_.geometry,
                                           options_.motion_noise));
  } else {
    ++totals_.rejected;  // a non-finite encoder reading: hold the state rather than poison it
  }

  measurements_.clear();
  if (options_.mode != AgentMode::kOdometry) {
    measurements_.push_back(
        estimation::MakeHeadingMeasurement(input.imu_yaw_rad, options_.imu_sigma_rad));
  }
  if (greedy && input.peer_fix_xy_m) {
    const double variance = input.peer_fix_sigma_m * input.peer_fix_sigma_m;
    measurements_.push_back(estimation::MakePositionFix(
        *input.peer_fix_xy_m, Eigen::Matrix2d::Identity() * variance, "peer_fix"));
  }
  Count(ekf_.Correct(measurements_, options_.gate_probability), false);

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
}

}  // namespace swarm::agent
