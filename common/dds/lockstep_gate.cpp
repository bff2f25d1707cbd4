#include "common/dds/lockstep_gate.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "common/process/stop_signal.h"

namespace swarm::dds {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

}  // namespace

LockstepGate::LockstepGate(std::string who, const std::vector<int>& robot_ids,
                           Reader<swarm_msg_PoseEstimate>& estimates,
                           Reader<swarm_msg_ProcessStatus>& statuses, WaitSet& waitset)
    : who_(std::move(who)), estimates_(estimates), statuses_(statuses), waitset_(waitset) {
  for (const int id : robot_ids) agents_[id] = Agent{};
}

int LockstepGate::Drain(int* monitors_ready) {
  int taken = estimates_.TakeEach([&](const swarm_msg_PoseEstimate& estimate) {
    auto it = agents_.find(estimate.robot_id);
    if (it == agents_.end()) return;
    if (!it->second.alive) {
      spdlog::info("{}: agent {} is back at step {}", who_, estimate.robot_id, estimate.step);
      it->second.alive = true;
    }
    it->second.last_reported_step = std::max(it->second.last_reported_step, estimate.step);
  });
  taken += statuses_.TakeEach([&](const swarm_msg_ProcessStatus& status) {
    if (status.role == swarm_msg_ROLE_MONITOR && status.state == swarm_msg_STATE_READY) {
      ++*monitors_ready;
    }
    if (status.role != swarm_msg_ROLE_AGENT) return;
    auto it = agents_.find(status.robot_id);
    if (it == agents_.end()) return;
    if (status.state == swarm_msg_STATE_READY) it->second.ready = true;
    if (status.state == swarm_msg_STATE_FAILED || status.state == swarm_msg_STATE_FINISHED) {
      if (it->second.alive) spdlog::warn("{}: agent {} left the run", who_, status.robot_id);
      it->second.alive = false;
    }
  });
  return taken;
}

void LockstepGate::Drain() {
  int ignored_monitors = 0;
  Drain(&ignored_monitors);
}

bool LockstepGate::AwaitStartup(const std::function<bool(int ready_agents)>& matched,
                                int expected_monitors, double timeout_s) {
  int monitors_ready = 0;
  const auto deadline = Clock::now() + Seconds(timeout_s);
  while (!StopRequested()) {
    Drain(&monitors_ready);
    int ready = 0;
    for (const auto& [id, agent] : agents_) ready += agent.ready ? 1 : 0;
    if (ready == static_cast<int>(agents_.size()) && monitors_ready >= expected_monitors &&
        matched(ready)) {
      return true;
    }
    if (Clock::now() > deadline) {
      for (auto& [id, agent] : agents_) {
        if (!agent.ready) {
          spdlog::warn("{}: agent {} not ready after {:.0f} s; starting without it", who_, id,
                       timeout_s);
          agent.alive = false;
        }
      }
      if (monitors_ready < expected_monitors) {
        spdlog::warn("{}: {} of {} monitors ready; starting anyway", who_, monitors_ready,
                     expected_monitors);
      }
      return ready > 0;
    }
    waitset_.Wait(std::chrono::milliseconds(50));
  }
  return false;
}

void LockstepGate::AwaitStep(int64_t step, double stall_timeout_s) {
  const auto deadline = Clock::now() + Seconds(stall_timeout_s);
  while (!StopRequested()) {
    Drain();
    bool all_done = true;
    for (const auto& [id, agent] : agents_) {
      if (agent.alive && agent.last_reported_step < step) all_done = false;
    }
    if (all_done) return;
    if (Clock::now() > deadline) {
      for (auto& [id, agent] : agents_) {
        if (agent.alive && agent.last_reported_step < step) {
          spdlog::warn("{}: agent {} stalled: no estimate for step {} within {:.1f} s; going on "
                       "without it", who_, id, step, stall_timeout_s);
          agent.alive = false;
        }
      }
      return;
    }
    waitset_.Wait(std::chrono::milliseconds(20));
  }
}

int LockstepGate::alive_count() const {
  int alive = 0;
  for (const auto& [id, agent] : agents_) alive += agent.alive ? 1 : 0;
  return alive;
}

}  // namespace swarm::dds
