#include "agent/agent_step.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <limits>

namespace swarm::agent {

AgentStep::AgentStep(const AgentStepOptions& options, AgentOutbox* outbox)
    : options_(options),
      sensor_covariance_(Eigen::Vector2d(options.range_sigma_m * options.range_sigma_m,
                                         options.bearing_sigma_rad * options.bearing_sigma_rad)
                             .asDiagonal()),
      outbox_(outbox),
      pipeline_(options.pipeline, options.start_pose, options.start_covariance),
      peers_(options.robot_id, options.robot_ids, options.pipeline.history_steps + 2),
      // A trial's first map is due one period into the run; a robot's one period after its
      // first frame (negative: not yet known).
      next_map_s_(options.channel ? options.map_period_s : -1.0) {
  if (options.channel) channel_.emplace(options.robot_id, *options.channel);
}

bool AgentStep::greedy() const { return IsGreedy(options_.pipeline.mode); }

void AgentStep::OnPeerEstimate(const PeerEstimate& estimate, double stamp_s) {
  if (estimate.robot_id == options_.robot_id || !peers_.known(estimate.robot_id)) return;
  if (channel_) {
    const comms::Verdict verdict =
        channel_->Admit(estimate.robot_id, comms::MessageKind::kEstimate, stamp_s);
    peers_.AddEstimate(estimate, verdict.delivered ? verdict.release_s : -1.0);
  } else if (greedy()) {
    peers_.AddEstimate(estimate);
  }
}

void AgentStep::OnPeerDetection(const DetectionOfUs& detection, double stamp_s) {
  if (!peers_.known(detection.detector_id)) return;
  if (channel_) {
    const comms::Verdict verdict =
        channel_->Admit(detection.detector_id, comms::MessageKind::kDetection, stamp_s);
    peers_.AddDetection(detection, verdict.delivered ? verdict.release_s : -1.0);
  } else if (greedy()) {
    peers_.AddDetection(detection);
  }
}

bool AgentStep::MayStep(double wall_s) {
  if (options_.lockstep && greedy() && last_step_ >= 0) {
    std::vector<int> missing;
    if (!peers_.Complete(last_step_, &missing)) {
      if (!waiting_since_s_) waiting_since_s_ = wall_s;
      if (wall_s - *waiting_since_s_ < options_.stall_timeout_s) return false;
      for (const int peer : missing) {
        spdlog::warn("agent {}: peer {} silent for step {}; going on without it",
                     options_.robot_id, peer, last_step_);
        peers_.MarkGone(peer);
      }
    }
  }
  waiting_since_s_.reset();
  return true;
}

void AgentStep::Advance(double wall_s) {
  while (!pending_.empty()) {
    const OwnedSensorFrame& frame = pending_.front();
    if (frame.sample.step <= last_step_) {
      spdlog::warn("agent {}: dropped out-of-order frame {} (last {})", options_.robot_id,
                   frame.sample.step, last_step_);
      pending_.pop_front();
      continue;
    }
    if (!MayStep(wall_s)) return;
    Step(frame, ToInput(frame.sample));
    pending_.pop_front();
  }
}

void AgentStep::Step(const OwnedSensorFrame& frame, StepInput input) {
  if (greedy() && last_step_ >= 0) {
    // With a channel a message is usable from the first step processed at or after its
    // release; without one, from its arrival (one that arrives after its step is replayed at
    // its stamp by the pipeline, within its history).
    const double release_by_s = channel_ ? frame.sample.stamp_s + 1e-9
                                         : std::numeric_limits<double>::infinity();
    input.peer_groups = peers_.TakeReleased(release_by_s, last_step_, sensor_covariance_);
  }
  input.peer_positions_m = peers_.LatestPositions();
  for (const LateFate& fate : pipeline_.Process(input)) {
    if (!channel_) continue;
    if (fate.fused) {
      channel_->CountLateFused(fate.peer_id);
    } else {
      channel_->CountTooOld(fate.peer_id);
    }
  }
  last_step_ = frame.sample.step;
  last_stamp_s_ = frame.sample.stamp_s;
  Publish(frame);
}

OwnEstimate AgentStep::CurrentEstimate(int64_t step, double stamp_s,
                                       std::vector<int32_t> detected_ids) const {
  OwnEstimate estimate;
  estimate.robot_id = options_.robot_id;
  estimate.step = step;
  estimate.stamp_s = stamp_s;
  estimate.pose = pipeline_.pose();
  estimate.covariance = pipeline_.covariance();
  estimate.fused_total = pipeline_.totals().fused;
  estimate.gated_total = pipeline_.totals().gated;
  estimate.rejected_total = pipeline_.totals().rejected;
  estimate.detected_ids = std::move(detected_ids);
  return estimate;
}

void AgentStep::Publish(const OwnedSensorFrame& frame) {
  // Our sightings of this step: published with our estimate now, fused by us when the seen
  // peers' estimates of this step reach us.
  const int64_t step = frame.sample.step;
  const double stamp_s = frame.sample.stamp_s;
  std::vector<OwnSighting> own_sightings;
  std::vector<int32_t> detected_ids;
  for (const swarm_msg_PeerSighting& sighting : frame.sightings) {
    if (!std::isfinite(sighting.range_m) || !std::isfinite(sighting.bearing_rad)) continue;
    own_sightings.push_back(
        {sighting.target_id, Eigen::Vector2d(sighting.range_m, sighting.bearing_rad)});
    detected_ids.push_back(sighting.target_id);
    outbox_->PublishDetection({options_.robot_id, sighting.target_id, step, stamp_s,
                               sighting.range_m, sighting.bearing_rad, options_.range_sigma_m,
                               options_.bearing_sigma_rad, pipeline_.pose(),
                               pipeline_.covariance()});
  }
  outbox_->PublishEstimate(CurrentEstimate(step, stamp_s, std::move(detected_ids)));
  peers_.AddOwnSightings(step, std::move(own_sightings));
  if (next_map_s_ < 0.0) next_map_s_ = stamp_s + options_.map_period_s;
  if (stamp_s >= next_map_s_) {
    outbox_->PublishMap(step, pipeline_.grid());
    if (channel_) outbox_->PublishCommsStats(step, *channel_, pipeline_.totals());
    next_map_s_ += options_.map_period_s;
  }
}

void AgentStep::PublishFinal() {
  outbox_->PublishMap(last_step_, pipeline_.grid());
  if (channel_) outbox_->PublishCommsStats(last_step_, *channel_, pipeline_.totals());
}

}  // namespace swarm::agent
