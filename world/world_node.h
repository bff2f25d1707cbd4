#pragma once

#include <string>

namespace swarm::world {

// The world's default thread count: see the measurement in docs (world_step_bench and a swarm
// run with each value on this 2-core machine).
inline constexpr int kDefaultWorldThreads = 1;

struct WorldNodeOptions {
  std::string scenario_path;
  std::string run_id = "default";
  std::string dds_config;     // empty: the built-in loopback config
  int expected_monitors = 1;  // monitors to wait for before step 0
  bool progress = true;       // "PROGRESS sim_s duration_s wall_s" lines on stdout
  // Threads that step the simulation (1 to 64); the frames do not depend on it.
  int threads = kDefaultWorldThreads;
};

// Runs the trial: waits for the agents (and monitors), then steps the simulation to the
// scenario's duration, in lockstep or real time. Returns the process exit code.
int RunWorldNode(const WorldNodeOptions& options);

}  // namespace swarm::world
