#pragma once

#include <optional>
#include <string>

#include "agent/agent_step.h"
#include "common/config/mode.h"
#include "scenario.pb.h"

namespace swarm::agent {

// The step options of `robot` in a trial of `scenario` run in `mode` (an agent mode): the
// virtual channel set, lockstep when the scenario paces in lockstep. Robot mode clears both.
AgentStepOptions AgentStepOptionsFromScenario(const config::Scenario& scenario,
                                              const config::Robot& robot, Mode mode);

// Loads the scenario at `path` into `scenario` and returns the trial step options of robot
// `robot_id` in it; std::nullopt after logging the one-line error (a bad-input exit).
std::optional<AgentStepOptions> LoadAgentStepOptions(const std::string& path, int robot_id,
                                                     Mode mode, config::Scenario* scenario);

}  // namespace swarm::agent
