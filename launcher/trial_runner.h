#pragma once

#include <string>

#include "common/config/mode.h"
#include "scenario.pb.h"

namespace swarm::launcher {

enum class Verbosity { kQuiet, kNormal, kVerbose };

struct TrialOptions {
  std::string scenario_file;   // the resolved scenario in the run folder
  Mode mode = Mode::kImu;
  std::string mode_label;      // the scenario's spelling of it: folder, results key, progress
  std::string mode_dir;        // DIR/<mode_label>: results and logs
  std::string bin_dir;         // where world, agent and monitor are
  std::string run_id;          // DDS partition, unique per trial
  std::string dds_config;
  Verbosity verbosity = Verbosity::kNormal;
  bool record = true;          // the monitor writes mode_dir/recording.mcap
  // Cross test (deploy/, issue 5): another agent binary, e.g. an aarch64 build, and a command
  // that runs it, split on spaces, its first word a path (exec does not search PATH), e.g.
  // "/usr/bin/qemu-aarch64 -E LD_PRELOAD=/abs/shim.so". Empty: bin_dir/agent, run directly.
  std::string agent_binary;
  std::string agent_wrapper;
};

struct TrialResult {
  int exit_code = 0;           // 0, or the launcher's exit code for this failure
  std::string error;           // what failed, with every child's exit
  double wall_s = 0.0;
};

// Runs one mode: monitor, one agent per robot and the world as separate processes in one
// process group; shows progress; stops the group when any of them fails or on a signal.
TrialResult RunTrial(const config::Scenario& scenario, const TrialOptions& options);

}  // namespace swarm::launcher
