// agent: one robot's estimator and mapper as a process (see agent_node.h; --robot: robot_node.h).
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>

#include "agent/agent_node.h"
#include "agent/robot_node.h"
#include "common/dds/dds_error.h"
#include "common/process/exit_codes.h"
#include "common/process/flags.h"
#include "common/process/stop_signal.h"

int main(int argc, char** argv) {
  swarm::agent::AgentNodeOptions options;
  std::string mode = "greedy";
  bool robot = false;
  std::string stall_policy = "predict";
  swarm::agent::RobotNodeOptions robot_options;
  swarm::FlagSet flags("agent", "One robot: EKF + occupancy mapper over DDS.");
  flags.Add("--id", &options.robot_id, "robot id (as in the scenario)");
  flags.Add("--mode", &mode, "odometry | imu | greedy (= greedy-naive) | greedy-naive | greedy-ci");
  flags.Add("--scenario", &options.scenario_path, "scenario file (text protobuf)");
  flags.Add("--run-id", &options.run_id, "DDS partition of this run");
  flags.Add("--dds-config", &options.dds_config, "Cyclone DDS config file (empty: loopback)");
  flags.Add("--idle-timeout", &options.idle_timeout_s, "seconds without sensor data before giving up (not with --robot)");
  flags.Add("--robot", &robot, "robot real-time mode: driven by the drivers' frames and the wall clock, no world, runs until SIGINT/SIGTERM");
  flags.Add("--stall-policy", &stall_policy, "--robot: predict (dead reckoning from the last wheel rates) | hold, while frames stall");
  flags.Add("--stall-after", &robot_options.stall.stall_after_s, "--robot: seconds without a frame that make a stall");
  flags.Add("--stall-max-predict", &robot_options.stall.max_predict_s, "--robot: seconds of dead reckoning before holding");
  flags.Add("--stall-rate-sigma", &robot_options.rate_sigma_rad_s, "--robot: wheel-rate error [rad/s, 1 sigma per step] while dead reckoning");
  if (const auto exit_code = flags.ParseOrExitCode(argc, argv)) return *exit_code;
  const auto parsed_mode = swarm::ParseMode(mode);
  if (!parsed_mode || !swarm::IsAgentMode(*parsed_mode)) {
    std::fprintf(stderr, "agent: --mode '%s' is not an agent mode (odometry, imu, greedy, greedy-naive, greedy-ci; centralized is a process of its own)\n", mode.c_str());
    return swarm::kExitBadInput;
  }
  options.mode = *parsed_mode;
  if (options.robot_id < 1 || options.scenario_path.empty()) {
    std::fprintf(stderr, "agent: --id (>= 1) and --scenario are required\n");
    return swarm::kExitBadInput;
  }
  const auto policy = swarm::agent::ParseStallPolicy(stall_policy);
  if (!policy) {
    std::fprintf(stderr, "agent: --stall-policy '%s' unknown (predict, hold)\n", stall_policy.c_str());
    return swarm::kExitBadInput;
  }
  const swarm::agent::StallOptions& stall = robot_options.stall;
  if (!(stall.stall_after_s > 0.0) || !(stall.max_predict_s >= 0.0) ||
      !(robot_options.rate_sigma_rad_s >= 0.0) || !std::isfinite(stall.stall_after_s) ||
      !std::isfinite(stall.max_predict_s) || !std::isfinite(robot_options.rate_sigma_rad_s)) {
    std::fprintf(stderr, "agent: --stall-after must be > 0, --stall-max-predict and --stall-rate-sigma >= 0\n");
    return swarm::kExitBadInput;
  }
  swarm::InstallStopSignalHandlers();
  try {
    if (robot) {
      robot_options.robot_id = options.robot_id;
      robot_options.mode = options.mode;
      robot_options.scenario_path = options.scenario_path;
      robot_options.run_id = options.run_id;
      robot_options.dds_config = options.dds_config;
      robot_options.stall.policy = *policy;
      return swarm::agent::RunRobotNode(robot_options);
    }
    return swarm::agent::RunAgentNode(options);
  } catch (const swarm::dds::DdsError& error) {
    spdlog::error("agent {}: DDS: {}", options.robot_id, error.what());
    return swarm::kExitRuntimeError;
  } catch (const std::exception& error) {
    spdlog::error("agent {}: {}", options.robot_id, error.what());
    return swarm::kExitRuntimeError;
  }
}
