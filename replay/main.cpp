// replay: a recorded dataset published over DDS in place of the simulated world (see
// replay_node.h).
#include <spdlog/spdlog.h>

#include <cstdio>

#include "common/dds/dds_error.h"
#include "common/process/exit_codes.h"
#include "common/process/flags.h"
#include "common/process/stop_signal.h"
#include "replay/replay_node.h"

int main(int argc, char** argv) {
  swarm::replay::ReplayNodeOptions options;
  bool quiet = false;
  swarm::FlagSet flags("replay", "Publishes a recorded dataset (the scenario's replay block) over DDS.");
  flags.Add("--scenario", &options.scenario_path, "scenario file (text protobuf) with a replay block");
  flags.Add("--run-id", &options.run_id, "DDS partition of this run");
  flags.Add("--dds-config", &options.dds_config, "Cyclone DDS config file (empty: loopback)");
  flags.Add("--monitors", &options.expected_monitors, "monitors to wait for before step 0");
  flags.Add("--no-progress", &quiet, "do not print PROGRESS lines");
  if (const auto exit_code = flags.ParseOrExitCode(argc, argv)) return *exit_code;
  if (options.scenario_path.empty()) {
    std::fprintf(stderr, "replay: --scenario is required\n");
    return swarm::kExitBadInput;
  }
  options.progress = !quiet;
  swarm::InstallStopSignalHandlers();
  try {
    return swarm::replay::RunReplayNode(options);
  } catch (const swarm::dds::DdsError& error) {
    spdlog::error("replay: DDS: {}", error.what());
    return swarm::kExitRuntimeError;
  } catch (const std::exception& error) {
    spdlog::error("replay: {}", error.what());
    return swarm::kExitRuntimeError;
  }
}
