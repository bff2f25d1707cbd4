#pragma once

#include <string>

#include "common/config/mode.h"

namespace swarm::agent {

struct AgentNodeOptions {
  int robot_id = 0;
  Mode mode = Mode::kGreedyNaive;  // an agent mode (IsAgentMode)
  std::string scenario_path;
  std::string run_id = "default";
  std::string dds_config;          // empty: the built-in loopback config
  double idle_timeout_s = 60.0;    // no sensor frame for this long: give up (exit 3)
};

// Runs one agent until the world reports the trial finished (or a signal, or the idle
// timeout). Returns the process exit code; DDS failures throw dds::DdsError.
int RunAgentNode(const AgentNodeOptions& options);

}  // namespace swarm::agent
