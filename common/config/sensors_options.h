#pragma once

#include <set>

#include "common/config/field_locator.h"
#include "sensors.pb.h"

namespace swarm::config {

// `proto` with its defaults, if every field is within the range idl/sensors.proto gives it. `at`
// locates the block (robot_model, sensors) in its file.
OptionsOrError<RobotModel> CreateRobotModelOptions(const RobotModel& proto, const FieldLocator& at);

// As CreateRobotModelOptions; `robot_ids` are the scenario's robots, which peer_fix.robots must
// name.
OptionsOrError<Sensors> CreateSensorsOptions(const Sensors& proto, const std::set<int>& robot_ids,
                                             const FieldLocator& at);

}  // namespace swarm::config
