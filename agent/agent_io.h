#pragma once

// The DDS side of an agent: every topic, reader and writer it has, in one place (a change of
// topics or partitions, say a robot's neighbourhood, is made here), and the adapter that moves
// samples between them and the DDS-free step logic (AgentStep).
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "agent/agent_outbox.h"
#include "agent/agent_step.h"
#include "common/dds/participant.h"
#include "common/dds/topics.h"
#include "common/dds/waitset.h"

namespace swarm::agent {

class AgentIo final : public AgentOutbox {
 public:
  // Joins partition `run_id` with the Cyclone config file `dds_config` (empty: loopback).
  AgentIo(int robot_id, const std::string& run_id, const std::string& dds_config);

  // Blocks until our estimates have every reader they will have (the peers, the world, the
  // monitor), our detections every peer's, and our readers every writer (the world's frames,
  // each peer's estimates and detections), or until `timeout_s` passes or a stop signal.
  // Returns "" or what is still missing (for a warning). See agent_node.cpp for why.
  std::string WaitForPeers(int peer_count, double timeout_s);

  // Blocks until any reader has data or `timeout` passes.
  void Wait(std::chrono::microseconds timeout) { waitset_.Wait(timeout); }
  // Hands every arrived peer estimate and detection of us to `step` (non-finite ones counted).
  void TakePeerMessages(AgentStep& step);
  // Tells `step` of peers that finished or failed; returns the world's final step once the
  // world reported it finished or failed (-1 until then).
  int64_t TakeStatuses(AgentStep& step);
  // Calls `on_frame` for each of our sensor frames that arrived, in arrival order.
  void TakeFrames(const std::function<void(const swarm_msg_SensorFrame&)>& on_frame);

  void PublishStatus(swarm_msg_ProcessState state, int64_t step, double stamp_s);
  // Waits (bounded) until every matched reader acknowledged our maps, counters, estimates and
  // detections: the monitor takes our goodbye as "nothing more from this agent".
  void WaitForAcks(std::chrono::milliseconds timeout);
  void WaitForStatusAcks(std::chrono::milliseconds timeout);

  void PublishEstimate(const OwnEstimate& estimate) override;
  void PublishDetection(const OwnDetection& detection) override;
  void PublishMap(int64_t step, const mapping::OccupancyGrid& grid) override;
  void PublishCommsStats(int64_t step, const comms::VirtualChannel& channel,
                         const StepTotals& totals) override;

 private:
  const int robot_id_;
  int64_t world_final_step_ = -1;
  dds::Participant participant_;
  dds::Topic<swarm_msg_SensorFrame> frame_topic_;  // ours only (per-robot topic)
  dds::Topic<swarm_msg_PoseEstimate> estimate_topic_;
  dds::Topic<swarm_msg_OccupancyMap> map_topic_;
  dds::Topic<swarm_msg_ProcessStatus> status_topic_;
  dds::Topic<swarm_msg_PeerDetection> detection_topic_;
  dds::Topic<swarm_msg_CommsStats> comms_topic_;
  dds::Reader<swarm_msg_SensorFrame> frames_;
  dds::Reader<swarm_msg_PoseEstimate> peer_estimates_;
  dds::Reader<swarm_msg_PeerDetection> peer_detections_;
  dds::Reader<swarm_msg_ProcessStatus> statuses_;
  dds::Writer<swarm_msg_PoseEstimate> estimates_;
  dds::Writer<swarm_msg_PeerDetection> detections_;
  dds::Writer<swarm_msg_OccupancyMap> maps_;
  dds::Writer<swarm_msg_CommsStats> comms_stats_;
  dds::Writer<swarm_msg_ProcessStatus> status_;
  dds::WaitSet waitset_;
};

}  // namespace swarm::agent
