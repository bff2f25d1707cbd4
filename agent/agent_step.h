#pragma once

// One agent's step logic between its DDS adapter and its pipeline, with no DDS in it: which
// peer messages may be fused and when, the lockstep rule, our sightings and estimate after
// each step, the map schedule. The lockstep trial (agent_node) and the robot mode
// (robot_node) both drive it; tests drive it with frames and each other's messages. Its edge
// types are the IDL's plain C structs for sensor frames (no DDS entity, no participant) and
// the agent's own types for everything else.
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "agent/agent_messages.h"
#include "agent/agent_outbox.h"
#include "agent/comms/virtual_channel.h"
#include "agent/peer_book.h"
#include "agent/pipeline/agent_pipeline.h"
#include "swarm_topics.h"

namespace swarm::agent {

struct AgentStepOptions {
  int robot_id = 0;
  PipelineOptions pipeline;  // its mode is the agent's (an agent mode, IsAgentMode)
  Pose2 start_pose = Pose2::Zero();
  Eigen::Matrix3d start_covariance = Eigen::Matrix3d::Identity();
  std::vector<int> robot_ids;    // every robot of the scenario, us included
  double range_sigma_m = 0.05;   // our peer sensor's noise (1 sigma), sent with our detections
  double bearing_sigma_rad = 0.02;
  double map_period_s = 1.0;     // > 0: a map at most this often [s of stamps]
  // Greedy modes: a step waits until every live peer's messages of the previous step are in
  // (or the peer is declared gone after `stall_timeout_s` of waiting), so a run fuses the
  // same measurements every time. Only in Advance (the trial's entry point).
  bool lockstep = false;
  double stall_timeout_s = 5.0;
  // Set (a trial): every peer message passes this seeded virtual channel (loss, latency,
  // partitions) and is fusable from the first step at or after its release; the first map is
  // due at `map_period_s`, and each map comes with the comms counters. Unset (a robot): a
  // message is fusable from its arrival, the first map is one period after the first frame.
  std::optional<comms::CommsOptions> channel;
};

class AgentStep {
 public:
  // `outbox` receives every publication and must outlive this object.
  AgentStep(const AgentStepOptions& options, AgentOutbox* outbox);

  // A peer's message as it arrived, every one (the lockstep rule counts arrivals; the channel
  // decides whether and when it may be fused). `stamp_s` is the sender's stamp. Messages of
  // unknown peers and our own are ignored; without a channel, non-greedy modes ignore all.
  void OnPeerEstimate(const PeerEstimate& estimate, double stamp_s);
  void OnPeerDetection(const DetectionOfUs& detection, double stamp_s);
  // A peer message refused on conversion (non-finite): counted only.
  void CountRejectedPeerSample() { ++rejected_peer_samples_; }
  // The peer finished or failed: the lockstep rule stops waiting for it.
  void OnPeerGone(int peer_id) { peers_.MarkGone(peer_id); }

  // Trial: frames are queued as they arrive and stepped in order by Advance, which drops a
  // frame not newer than the last step and holds the queue while the lockstep rule waits.
  // `wall_s` is any monotonic clock in seconds (the stall timeout is measured on it).
  void Enqueue(OwnedSensorFrame frame) { pending_.push_back(std::move(frame)); }
  void Advance(double wall_s);
  bool has_pending() const { return !pending_.empty(); }

  // Robot mode: the caller screens the frame, converts it with ToInput (which takes the
  // encoder increments, so exactly once per accepted frame, in order), may adjust the input
  // and steps it now.
  StepInput ToInput(const swarm_msg_SensorFrame& frame) { return ToStepInput(frame, encoders_); }
  void Step(const OwnedSensorFrame& frame, StepInput input);

  // Every live peer's messages of the last step are in (the lockstep rule's condition).
  bool PeersComplete() const { return peers_.Complete(last_step_); }
  // The final map (and comms counters with a channel), at the last step.
  void PublishFinal();
  // Our current estimate as published after a step, stamped `step`/`stamp_s`.
  OwnEstimate CurrentEstimate(int64_t step, double stamp_s,
                              std::vector<int32_t> detected_ids) const;

  const AgentPipeline& pipeline() const { return pipeline_; }
  const comms::VirtualChannel* channel() const { return channel_ ? &*channel_ : nullptr; }
  int64_t last_step() const { return last_step_; }  // -1 before the first step
  double last_stamp_s() const { return last_stamp_s_; }
  int64_t rejected_peer_samples() const { return rejected_peer_samples_; }

 private:
  bool greedy() const;
  // The lockstep rule for the next step; declares peers gone once the stall timeout passed.
  bool MayStep(double wall_s);
  // Our sightings and estimate of the step just taken, and the map when it is due.
  void Publish(const OwnedSensorFrame& frame);

  const AgentStepOptions options_;
  const Eigen::Matrix2d sensor_covariance_;  // diag(range^2, bearing^2)
  AgentOutbox* const outbox_;
  AgentPipeline pipeline_;
  PeerBook peers_;
  std::optional<comms::VirtualChannel> channel_;
  EncoderTracker encoders_;
  std::deque<OwnedSensorFrame> pending_;
  std::optional<double> waiting_since_s_;  // lockstep: when the current wait began
  int64_t last_step_ = -1;
  double last_stamp_s_ = 0.0;
  double next_map_s_;
  int64_t rejected_peer_samples_ = 0;
};

}  // namespace swarm::agent
