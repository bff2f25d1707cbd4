#include "agent/agent_io.h"

#include <fmt/format.h>

#include <chrono>

#include "agent/agent_messages.h"
#include "common/dds/lifecycle.h"
#include "common/dds/match_wait.h"
#include "common/process/stop_signal.h"

namespace swarm::agent {

AgentIo::AgentIo(int robot_id, const std::string& run_id, const std::string& dds_config)
    : robot_id_(robot_id),
      participant_(dds::kDomainId, dds_config, run_id),
      frame_topic_(participant_, robot_id),
      estimate_topic_(participant_),
      map_topic_(participant_),
      status_topic_(participant_),
      detection_topic_(participant_),
      comms_topic_(participant_),
      frames_(participant_, frame_topic_),
      peer_estimates_(participant_, estimate_topic_),
      peer_detections_(participant_, detection_topic_),
      statuses_(participant_, status_topic_),
      estimates_(participant_, estimate_topic_),
      detections_(participant_, detection_topic_),
      maps_(participant_, map_topic_),
      comms_stats_(participant_, comms_topic_),
      status_(participant_, status_topic_),
      waitset_(participant_) {
  waitset_.AttachReader(frames_.handle());
  waitset_.AttachReader(statuses_.handle());
  waitset_.AttachReader(peer_estimates_.handle());
  waitset_.AttachReader(peer_detections_.handle());
}

std::string AgentIo::WaitForPeers(int peer_count, double timeout_s) {
  // Our own reader and writer of a topic match each other too (one participant), so each
  // count holds one more than the others.
  const int estimate_readers = peer_count + 3;  // the peers, the world, the monitor, us
  const int peer_writers = peer_count + 1;      // the peers and us
  dds::MatchWait wait(participant_);
  wait.Require(estimates_, estimate_readers);
  wait.Require(detections_, peer_writers);
  wait.Require(frames_, 1);
  wait.Require(peer_estimates_, peer_writers);
  wait.Require(peer_detections_, peer_writers);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_s));
  if (wait.Wait(deadline, [] { return StopRequested(); })) return "";
  return fmt::format("estimate readers {} of {}, frame writers {} of 1, peer estimate writers {} "
                     "of {}", estimates_.MatchedReaders(), estimate_readers,
                     frames_.MatchedWriters(), peer_estimates_.MatchedWriters(), peer_writers);
}

void AgentIo::TakePeerMessages(AgentStep& step) {
  peer_estimates_.TakeEach([&](const swarm_msg_PoseEstimate& msg) {
    if (msg.robot_id == robot_id_) return;
    if (auto estimate = FromEstimateMsg(msg)) {
      step.OnPeerEstimate(*estimate, msg.stamp_s);
    } else {
      step.CountRejectedPeerSample();
    }
  });
  peer_detections_.TakeEach([&](const swarm_msg_PeerDetection& msg) {
    if (msg.target_id != robot_id_) return;  // a detection of another robot
    if (auto detection = FromDetectionMsg(msg)) {
      step.OnPeerDetection(*detection, msg.stamp_s);
    } else {
      step.CountRejectedPeerSample();
    }
  });
}

int64_t AgentIo::TakeStatuses(AgentStep& step) {
  statuses_.TakeEach([&](const swarm_msg_ProcessStatus& s) {
    const bool ended = s.state == swarm_msg_STATE_FINISHED || s.state == swarm_msg_STATE_FAILED;
    if (!ended) return;
    if (s.role == swarm_msg_ROLE_WORLD) world_final_step_ = s.step;
    if (s.role == swarm_msg_ROLE_AGENT && s.robot_id != robot_id_) step.OnPeerGone(s.robot_id);
  });
  return world_final_step_;
}

void AgentIo::TakeFrames(const std::function<void(const swarm_msg_SensorFrame&)>& on_frame) {
  frames_.TakeEach(on_frame);
}

void AgentIo::PublishStatus(swarm_msg_ProcessState state, int64_t step, double stamp_s) {
  dds::PublishStatus(status_, swarm_msg_ROLE_AGENT, robot_id_, state, step, stamp_s);
}

void AgentIo::WaitForAcks(std::chrono::milliseconds timeout) {
  maps_.WaitForAcks(timeout);
  comms_stats_.WaitForAcks(timeout);
  estimates_.WaitForAcks(timeout);
  detections_.WaitForAcks(timeout);
}

void AgentIo::WaitForStatusAcks(std::chrono::milliseconds timeout) {
  status_.WaitForAcks(timeout);
}

void AgentIo::PublishEstimate(const OwnEstimate& estimate) {
  estimates_.Write(ToEstimateMsg(estimate));
}

void AgentIo::PublishDetection(const OwnDetection& detection) {
  detections_.Write(ToDetectionMsg(detection));
}

void AgentIo::PublishMap(int64_t step, const mapping::OccupancyGrid& grid) {
  const std::vector<uint8_t> confidence = MapConfidence(grid);
  maps_.Write(ToMapMsg(robot_id_, step, grid, confidence));
}

void AgentIo::PublishCommsStats(int64_t step, const comms::VirtualChannel& channel,
                                const StepTotals& totals) {
  const std::vector<swarm_msg_CommsLink> links = CommsLinks(channel);
  comms_stats_.Write(ToCommsStatsMsg(robot_id_, step, totals, links));
}

}  // namespace swarm::agent
