#include "replay/scenario_options.h"

#include <filesystem>

namespace swarm::replay {

ReplayOptions ReplayOptionsFromScenario(const config::Scenario& scenario) {
  const config::Replay& replay = scenario.replay();
  ReplayOptions options;
  options.step_s = scenario.timing().step_s();
  options.start_offset_s = replay.start_offset_s();
  options.duration_s = scenario.duration_s();
  options.max_truth_gap_s = replay.max_truth_gap_s();
  options.min_range_m = replay.min_range_m();
  options.max_range_m = replay.max_range_m();
  options.odometry_delay_s = replay.odometry_delay_s();
  options.camera_latency_s = replay.camera_latency_s();
  options.range_bias_m[0] = replay.range_bias_m();
  options.range_bias_m[1] = replay.range_bias_per_rad();
  options.range_bias_m[2] = replay.range_bias_per_rad2();
  options.robot_range_bias_m = replay.robot_range_bias_m();
  return options;
}

std::string DatasetPath(const config::Scenario& scenario, const std::string& scenario_directory) {
  const std::filesystem::path path(scenario.replay().dataset_path());
  if (path.is_absolute() || scenario_directory.empty()) return path.string();
  return (std::filesystem::path(scenario_directory) / path).string();
}

std::string LoadReplay(const config::Scenario& scenario, const std::string& scenario_directory,
                       ReplayTimeline* timeline) {
  if (!scenario.has_replay()) return "the scenario has no replay block";
  if (scenario.replay().dataset_path().empty()) {
    return "scenario '" + scenario.name() +
           "' replays a dataset: give its folder with --dataset PATH (e.g. the unpacked "
           "MRCLAM_Dataset6)";
  }
  const std::string path = DatasetPath(scenario, scenario_directory);
  if (!std::filesystem::is_directory(path)) {
    return path + ": no such dataset folder (unpack e.g. MRCLAM_Dataset6.tar.xz and pass "
                  "--dataset with its folder)";
  }
  const datasets::MrclamLoadResult loaded = datasets::LoadMrclamDataset(path);
  if (!loaded.dataset) return loaded.error;
  std::vector<int> ids;
  for (const config::Robot& robot : scenario.robot()) ids.push_back(robot.id());
  ReplayBuildResult built = BuildReplayTimeline(*loaded.dataset, ReplayOptionsFromScenario(scenario), ids);
  if (!built.timeline) return built.error;
  *timeline = std::move(*built.timeline);
  return "";
}

void FillScenarioFromReplay(const ReplayTimeline& timeline, const std::string& dataset_path,
                            config::Scenario* scenario) {
  scenario->clear_robot();
  for (const ReplayRobot& robot : timeline.robots) {
    config::Robot* out = scenario->add_robot();
    out->set_id(robot.id);
    out->mutable_start()->set_x_m(robot.start[kX]);
    out->mutable_start()->set_y_m(robot.start[kY]);
    out->mutable_start()->set_theta_rad(robot.start[kTheta]);
  }
  scenario->clear_landmark();
  for (const auto& [id, survey] : timeline.landmarks) {
    config::Landmark* landmark = scenario->add_landmark();
    landmark->set_id(id);
    landmark->set_x_m(survey.x_m);
    landmark->set_y_m(survey.y_m);
    landmark->set_sigma_x_m(survey.sigma_x_m);
    landmark->set_sigma_y_m(survey.sigma_y_m);
  }
  scenario->mutable_replay()->set_dataset_path(std::filesystem::absolute(dataset_path).lexically_normal().string());
  scenario->set_duration_s(timeline.duration_s());
}

}  // namespace swarm::replay
