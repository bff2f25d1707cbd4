#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "common/dds/topics.h"
#include "common/dds/waitset.h"
#include "swarm_topics.h"

namespace swarm::dds {

// The stepping process's side of lockstep (the world, or a replayed dataset standing in for
// it): what it knows of each agent, read from the agents' estimates (an agent's estimate of
// step k is its "step k done") and lifecycle statuses. Estimates and statuses of robots it does
// not step are ignored.
class LockstepGate {
 public:
  struct Agent {
    int64_t last_reported_step = -1;
    bool ready = false;
    bool alive = true;
  };

  // `who` names the stepping process in its log lines. The readers and the waitset they are
  // attached to must outlive the gate.
  LockstepGate(std::string who, const std::vector<int>& robot_ids,
               Reader<swarm_msg_PoseEstimate>& estimates,
               Reader<swarm_msg_ProcessStatus>& statuses, WaitSet& waitset);

  // Waits until every agent and `expected_monitors` monitors reported ready and
  // `matched(ready_agents)` holds (the caller's writers reach them), or `timeout_s` passes:
  // agents not ready by then are left out (they may still join). False when no agent is ready
  // or a stop was requested.
  bool AwaitStartup(const std::function<bool(int ready_agents)>& matched, int expected_monitors,
                    double timeout_s);
  // Blocks until every live agent reported `step`; an agent silent for `stall_timeout_s` is
  // declared dead and no longer waited for (it is alive again when it reports).
  void AwaitStep(int64_t step, double stall_timeout_s);
  // Takes what arrived without waiting (real-time pacing keeps the books this way).
  void Drain();

  int alive_count() const;
  size_t agent_count() const { return agents_.size(); }

 private:
  int Drain(int* monitors_ready);

  std::string who_;
  std::map<int, Agent> agents_;
  Reader<swarm_msg_PoseEstimate>& estimates_;
  Reader<swarm_msg_ProcessStatus>& statuses_;
  WaitSet& waitset_;
};

}  // namespace swarm::dds
