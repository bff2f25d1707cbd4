#include "world/scenario_options.h"

#include <algorithm>
#include <numbers>

#include "common/config/pose_conversion.h"

namespace swarm::world {

WorldOptions WorldOptionsFromScenario(const config::Scenario& scenario) {
  WorldOptions options;
  options.step_s = scenario.timing().step_s();
  options.geometry.wheel_radius_m = scenario.robot_model().wheel_radius_m();
  options.geometry.wheel_base_m = scenario.robot_model().wheel_base_m();
  options.robot_radius_m = scenario.robot_model().body_radius_m();
  const config::Sensors& sensors = scenario.sensors();
  options.lidar.fov_rad = sensors.lidar().fov_deg() * std::numbers::pi / 180.0;
  options.lidar.beams = sensors.lidar().beams();
  options.lidar.max_range_m = sensors.lidar().max_range_m();
  options.lidar.range_sigma_m = sensors.lidar().range_sigma_m();
  options.slip.random_sigma = sensors.slip().random_sigma();
  options.slip.left_scale = sensors.slip().left_scale();
  options.slip.right_scale = sensors.slip().right_scale();
  options.imu.yaw_sigma_rad = sensors.imu().yaw_sigma_rad();
  options.peer_fix.enabled = sensors.peer_fix().enabled();
  options.peer_fix.period_s = sensors.peer_fix().period_s();
  options.peer_fix.sigma_m = sensors.peer_fix().sigma_m();
  const config::PeerSensor& peer = sensors.peer_sensor();
  options.peer_sensor.enabled = peer.enabled();
  options.peer_sensor.range_m = peer.range_m();
  options.peer_sensor.fov_rad = peer.fov_deg() * std::numbers::pi / 180.0;
  options.peer_sensor.range_sigma_m = peer.range_sigma_m();
  options.peer_sensor.bearing_sigma_rad = peer.bearing_sigma_rad();
  options.peer_sensor.detection_probability = peer.detection_probability();
  options.seed = scenario.seed();
  return options;
}

std::vector<RobotSpec> RobotSpecsFromScenario(const config::Scenario& scenario) {
  const auto& fix_robots = scenario.sensors().peer_fix().robots();
  std::vector<RobotSpec> specs;
  for (const config::Robot& robot : scenario.robot()) {
    RobotSpec spec{robot.id(),
                   config::ToPose2(robot.start())};
    spec.stationary = robot.anchor() == config::Robot::BEACON;
    spec.absolute_fix = fix_robots.empty() ||
                        std::find(fix_robots.begin(), fix_robots.end(), robot.id()) != fix_robots.end();
    specs.push_back(spec);
  }
  return specs;
}

}  // namespace swarm::world
