#pragma once

#include "agent/comms/link_faults.h"
#include "agent/pipeline/agent_pipeline.h"
#include "scenario.pb.h"

#include <string>
#include <vector>

namespace swarm::agent {

// Loads the scenario at `path` and finds robot `robot_id` in it. Returns "" or the one-line
// error to print (a bad-input exit).
std::string LoadAgentScenario(const std::string& path, int robot_id, config::Scenario* scenario,
                              config::Robot* robot);

// The agent's part of a scenario, as the pipeline's plain options.
PipelineOptions PipelineOptionsFromScenario(const config::Scenario& scenario, Mode mode);

// The scenario's comms block as the virtual channel's options.
comms::CommsOptions CommsOptionsFromScenario(const config::Scenario& scenario);

// R of the peer range-bearing sensor the scenario describes: diag(range^2, bearing^2).
Eigen::Matrix2d PeerSensorCovarianceFromScenario(const config::Scenario& scenario);

// Every robot id of the scenario, in file order.
std::vector<int> RobotIdsFromScenario(const config::Scenario& scenario);

// The start covariance the scenario gives `robot` (diagonal; a beacon's is its survey's).
Eigen::Matrix3d StartCovarianceFromScenario(const config::Scenario& scenario,
                                            const config::Robot& robot);

}  // namespace swarm::agent
