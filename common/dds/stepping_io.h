#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/dds/participant.h"
#include "common/dds/topics.h"
#include "common/dds/waitset.h"

namespace swarm::dds {

// The DDS side of the process that steps a run (the simulated world, or a replayed dataset in
// its place): one sensor-frame writer per robot, the truth writer and its lifecycle out; the
// agents' estimates (their "step done") and everyone's lifecycle in.
struct SteppingIo {
  SteppingIo(const std::string& dds_config, const std::string& run_id,
             const std::vector<int>& robot_ids);

  // How many robots' frame writers have at least one reader (their agent).
  int MatchedAgents() const;
  // Whether our writers reach `ready_agents` agents and `monitors` monitors (LockstepGate's
  // startup condition).
  bool Reaches(int ready_agents, int monitors) const;
  // The lifecycle's last word (finished, or failed), then a bounded wait for every writer's
  // samples to be acknowledged, so the last frames and truths are not lost on exit.
  void SayGoodbye(bool failed, int64_t last_step, double sim_time_s, double duration_s);

  Participant participant;
  Topic<swarm_msg_GroundTruth> truth_topic;
  Topic<swarm_msg_PoseEstimate> estimate_topic;
  Topic<swarm_msg_ProcessStatus> status_topic;
  Writer<swarm_msg_GroundTruth> truths;
  Writer<swarm_msg_ProcessStatus> status;
  Reader<swarm_msg_PoseEstimate> estimates;
  Reader<swarm_msg_ProcessStatus> statuses;
  WaitSet waitset;
  // Declared last: destroyed before the participant that owns them.
  std::vector<std::unique_ptr<Topic<swarm_msg_SensorFrame>>> frame_topics;
  std::map<int, std::unique_ptr<Writer<swarm_msg_SensorFrame>>> frames;
};

}  // namespace swarm::dds
