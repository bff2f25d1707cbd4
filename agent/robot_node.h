#pragma once

#include <string>

#include "agent/dead_reckoning.h"
#include "common/config/mode.h"
#include "agent/stall_monitor.h"

namespace swarm::agent {

// What a robot runs (`agent --robot`): driven by the sensor frames its drivers publish and by
// the wall clock, with no world, no lockstep and no end of trial. Each accepted frame is one
// pipeline step and one published estimate; frames are screened (duplicates, out of order,
// non-finite: counted, never fused); when the stream stalls the agent says so once, keeps
// publishing at the scenario's step rate (dead-reckoned or held, StallOptions) and says so
// again when frames return. Peer measurements are fused when they are already in: nobody
// waits for anybody. Runs until SIGINT/SIGTERM, then publishes its final map and status.
// Under systemd (Type=notify) it reports READY=1, WATCHDOG=1 and STOPPING=1.
struct RobotNodeOptions {
  int robot_id = 0;
  Mode mode = Mode::kGreedyNaive;  // an agent mode (IsAgentMode)
  std::string scenario_path;
  std::string run_id = "default";
  std::string dds_config;  // empty: the built-in loopback config
  StallOptions stall;
  double rate_sigma_rad_s = 0.5;  // DeadReckoningOptions::rate_sigma_rad_s
};

// Returns the process exit code: 0 after a stop signal, 2 on a bad scenario; DDS failures
// throw dds::DdsError.
int RunRobotNode(const RobotNodeOptions& options);

}  // namespace swarm::agent
