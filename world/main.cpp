// world: the arena, the robots' kinematics and sensors, as a process (see world_node.h).
#include <spdlog/spdlog.h>

#include <cstdio>

#include "common/dds/dds_error.h"
#include "common/process/exit_codes.h"
#include "common/process/flags.h"
#include "common/process/stop_signal.h"
#include "world/world_node.h"

int main(int argc, char** argv) {
  swarm::world::WorldNodeOptions options;
  bool quiet = false;
  swarm::FlagSet flags("world", "Simulates the arena, robots and sensors; publishes over DDS.");
  flags.Add("--scenario", &options.scenario_path, "scenario file (text protobuf)");
  flags.Add("--run-id", &options.run_id, "DDS partition of this run");
  flags.Add("--dds-config", &options.dds_config, "Cyclone DDS config file (empty: loopback)");
  flags.Add("--monitors", &options.expected_monitors, "monitors to wait for before step 0");
  flags.Add("--no-progress", &quiet, "do not print PROGRESS lines");
  flags.Add("--threads", &options.threads, "threads stepping the simulation, 1 to 64 (same output)");
  if (const auto exit_code = flags.ParseOrExitCode(argc, argv)) return *exit_code;
  if (options.scenario_path.empty()) {
    std::fprintf(stderr, "world: --scenario is required\n");
    return swarm::kExitBadInput;
  }
  if (options.threads < 1 || options.threads > 64) {
    std::fprintf(stderr, "world: --threads %d is outside 1..64 (give 1 or 2 here)\n", options.threads);
    return swarm::kExitBadInput;
  }
  options.progress = !quiet;
  swarm::InstallStopSignalHandlers();
  try {
    return swarm::world::RunWorldNode(options);
  } catch (const swarm::dds::DdsError& error) {
    spdlog::error("world: DDS: {}", error.what());
    return swarm::kExitRuntimeError;
  } catch (const std::exception& error) {
    spdlog::error("world: {}", error.what());
    return swarm::kExitRuntimeError;
  }
}
