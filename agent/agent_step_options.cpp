#include "agent/agent_step_options.h"

#include <spdlog/spdlog.h>

#include "agent/scenario_options.h"
#include "common/config/pose_conversion.h"

namespace swarm::agent {

AgentStepOptions AgentStepOptionsFromScenario(const config::Scenario& scenario,
                                              const config::Robot& robot, Mode mode) {
  AgentStepOptions options;
  options.robot_id = robot.id();
  options.pipeline = PipelineOptionsFromScenario(scenario, mode);
  // The paper's one-time initial pose capture: the agent starts where the scenario puts it.
  options.start_pose = config::ToPose2(robot.start());
  options.start_covariance = StartCovarianceFromScenario(scenario, robot);
  options.robot_ids = RobotIdsFromScenario(scenario);
  options.range_sigma_m = scenario.sensors().peer_sensor().range_sigma_m();
  options.bearing_sigma_rad = scenario.sensors().peer_sensor().bearing_sigma_rad();
  options.map_period_s = scenario.mapper().publish_period_s();
  options.lockstep = scenario.timing().pacing() == config::Timing::LOCKSTEP;
  options.stall_timeout_s = scenario.timing().stall_timeout_s();
  options.channel = CommsOptionsFromScenario(scenario);
  return options;
}

std::optional<AgentStepOptions> LoadAgentStepOptions(const std::string& path, int robot_id,
                                                     Mode mode, config::Scenario* scenario) {
  config::Robot robot;
  if (const std::string error = LoadAgentScenario(path, robot_id, scenario, &robot);
      !error.empty()) {
    spdlog::error("{}", error);
    return std::nullopt;
  }
  return AgentStepOptionsFromScenario(*scenario, robot, mode);
}

}  // namespace swarm::agent
