#pragma once

#include <string>

namespace swarm::replay {

struct ReplayNodeOptions {
  std::string scenario_path;
  std::string run_id = "default";
  std::string dds_config;     // empty: the built-in loopback config
  int expected_monitors = 1;  // monitors to wait for before step 0
  bool progress = true;       // "PROGRESS sim_s duration_s wall_s" lines on stdout
};

// The world's stand-in for a recorded dataset: waits for the agents (and monitors) as the
// world does, then publishes every robot's recorded frame of each step and the truth where
// the dataset has it, in lockstep or real time (the scenario's timing). To the agents and
// the monitor it is the world (role ROLE_WORLD). Returns the process exit code.
int RunReplayNode(const ReplayNodeOptions& options);

}  // namespace swarm::replay
