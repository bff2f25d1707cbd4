#include "agent/scenario_options.h"

#include <cmath>

#include "common/config/scenario_loader.h"

namespace swarm::agent {

std::string LoadAgentScenario(const std::string& path, int robot_id, config::Scenario* scenario,
                              config::Robot* robot) {
  config::ScenarioLoadResult loaded = config::LoadScenario(path);
  if (!loaded.scenario) return loaded.error;
  for (const config::Robot& candidate : loaded.scenario->robot()) {
    if (candidate.id() != robot_id) continue;
    *robot = candidate;
    *scenario = std::move(*loaded.scenario);
    return "";
  }
  return path + ": no robot with id " + std::to_string(robot_id) +
         " (did you add it to the scenario file?)";
}

PipelineOptions PipelineOptionsFromScenario(const config::Scenario& scenario, Mode mode) {
  PipelineOptions options;
  options.mode = mode;
  options.step_s = scenario.timing().step_s();
  options.geometry.wheel_radius_m = scenario.robot_model().wheel_radius_m();
  options.geometry.wheel_base_m = scenario.robot_model().wheel_base_m();

  const config::Estimator& estimator = scenario.estimator();
  options.motion_noise.model = estimator.process_noise() == config::Estimator::CONSTANT
                                   ? estimation::MotionNoiseOptions::Model::kConstant
                                   : estimation::MotionNoiseOptions::Model::kWheelSlip;
  options.motion_noise.slip_sigma = estimator.slip_sigma();
  options.motion_noise.scale_sigma = estimator.scale_sigma();
  if (estimator.wheel_scale_model() != config::Estimator::WHITE &&
      estimator.wheel_scale_sigma() > 0.0) {
    // The wheel-scale states carry the bias; the white stand-in would count it twice.
    options.wheel_scale_sigma = estimator.wheel_scale_sigma();
    options.wheel_scale_states = estimator.wheel_scale_model() == config::Estimator::ESTIMATE
                                     ? estimation::WheelScaleStates::kEstimate
                                     : estimation::WheelScaleStates::kConsider;
    options.motion_noise.scale_sigma = 0.0;
  }
  const config::VelocityOdometryNoise& velocity = scenario.velocity_noise();
  options.velocity_noise.v_fraction = velocity.v_fraction();
  options.velocity_noise.v_floor = velocity.v_floor_m_s();
  options.velocity_noise.w_fraction = velocity.w_fraction();
  options.velocity_noise.w_per_v = velocity.w_per_v();
  options.velocity_noise.w_floor = velocity.w_floor_rad_s();
  options.velocity_noise.v_gain = velocity.v_gain();
  options.velocity_noise.w_gain = velocity.w_gain();
  for (const config::Landmark& landmark : scenario.landmark()) {
    KnownLandmark& known = options.landmarks[landmark.id()];
    known.position_m = Eigen::Vector2d(landmark.x_m(), landmark.y_m());
    known.covariance = Eigen::Vector2d(landmark.sigma_x_m() * landmark.sigma_x_m(),
                                       landmark.sigma_y_m() * landmark.sigma_y_m())
                           .asDiagonal();
  }
  // The landmarks are read by the camera that reads the peers.
  options.landmark_sensor_covariance = PeerSensorCovarianceFromScenario(scenario);
  options.imu_sigma_rad = estimator.imu_sigma_rad();
  options.ci.one_weight_per_step = scenario.greedy_ci().one_weight_per_step();
  options.ci.correlation_bound = scenario.greedy_ci().correlation_bound();
  options.gate_probability = estimator.gate_probability();

  const config::Mapper& mapper = scenario.mapper();
  options.grid.width_cells = mapper.width_cells();
  options.grid.height_cells = mapper.height_cells();
  options.grid.resolution_m = mapper.resolution_m();
  // The grid is centred on the arena's origin, as the paper's is.
  options.grid.origin_m = Eigen::Vector2d(-0.5 * mapper.width_cells() * mapper.resolution_m(),
                                          -0.5 * mapper.height_cells() * mapper.resolution_m());
  options.grid.hit_increment = mapper.hit_increment();
  options.grid.miss_decrement = mapper.miss_decrement();
  options.grid.max_confidence = mapper.max_confidence();
  options.grid.occupied_threshold = mapper.occupied_threshold();
  options.mapper.min_range_m = mapper.min_range_m();
  options.mapper.max_range_m = mapper.max_range_m();
  options.mapper.beam_stride = mapper.beam_stride();
  options.mapper.max_turn_rate_rad_s = mapper.max_turn_rate_rad_s();
  options.mapper.peer_mask_radius_m = mapper.peer_mask_radius_m();

  const config::Comms& comms = scenario.comms();
  switch (comms.late_policy()) {
    case config::Comms::AS_CURRENT: options.late_policy = LatePolicy::kAsCurrent; break;
    case config::Comms::DROP_LATE: options.late_policy = LatePolicy::kDrop; break;
    default: options.late_policy = LatePolicy::kReplay; break;
  }
  options.history_steps = static_cast<int>(std::ceil(comms.history_s() / options.step_s));
  return options;
}

namespace {

comms::LinkFaults LinkFaultsFrom(const config::LinkFaults& faults) {
  comms::LinkFaults out;
  out.loss = faults.loss();
  out.burst_length = faults.burst_length();
  out.latency_s = faults.latency_ms() * 1e-3;
  out.jitter_s = faults.jitter_ms() * 1e-3;
  out.max_messages_per_s = faults.max_messages_per_s();
  return out;
}

}  // namespace

comms::CommsOptions CommsOptionsFromScenario(const config::Scenario& scenario) {
  const config::Comms& in = scenario.comms();
  comms::CommsOptions options;
  options.seed = scenario.seed();
  options.faults = LinkFaultsFrom(in.faults());
  for (const config::LinkOverride& link : in.link()) {
    options.overrides.push_back({link.sender(), link.receiver(), LinkFaultsFrom(link.faults())});
  }
  for (const config::Partition& partition : in.partition()) {
    options.partitions.push_back(
        {partition.start_s(), partition.end_s(),
         std::vector<int>(partition.group_a().begin(), partition.group_a().end()),
         std::vector<int>(partition.group_b().begin(), partition.group_b().end())});
  }
  for (const config::Dropout& dropout : in.dropout()) {
    options.dropouts.push_back({dropout.robot(), dropout.start_s(), dropout.end_s()});
  }
  return options;
}

Eigen::Matrix2d PeerSensorCovarianceFromScenario(const config::Scenario& scenario) {
  const config::PeerSensor& sensor = scenario.sensors().peer_sensor();
  return Eigen::Vector2d(sensor.range_sigma_m() * sensor.range_sigma_m(),
                         sensor.bearing_sigma_rad() * sensor.bearing_sigma_rad())
      .asDiagonal();
}

std::vector<int> RobotIdsFromScenario(const config::Scenario& scenario) {
  std::vector<int> ids;
  for (const config::Robot& robot : scenario.robot()) ids.push_back(robot.id());
  return ids;
}

Eigen::Matrix3d StartCovarianceFromScenario(const config::Scenario& scenario,
                                            const config::Robot& robot) {
  const double sigma_xy = robot.anchor() == config::Robot::BEACON
                              ? scenario.estimator().beacon_sigma_m()
                              : scenario.estimator().initial_sigma_xy_m();
  const double sigma_theta = scenario.estimator().initial_sigma_theta_rad();
  return Eigen::Vector3d(sigma_xy * sigma_xy, sigma_xy * sigma_xy, sigma_theta * sigma_theta)
      .asDiagonal();
}

}  // namespace swarm::agent
