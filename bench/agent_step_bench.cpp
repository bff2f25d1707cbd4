// agent_step_bench: the agent's per-step work (EKF predict + greedy correction + one
// URG-04LX scan into the 15 m occupancy map) on frames the world simulator makes, with no DDS
// and no I/O. For bench/agent_budget.sh: it prints the time per step on this host, and under
// `valgrind --tool=callgrind --toggle-collect='*AgentPipeline::Process*'` the instruction count
// of exactly the measured steps (frames are generated before, outside Process).
//
//   agent_step_bench [--scenario FILE] [--robot ID] [--steps N] [--mode greedy]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "agent/pipeline/agent_pipeline.h"
#include "agent/scenario_options.h"
#include "common/config/pose_conversion.h"
#include "common/config/scenario_loader.h"
#include "common/process/flags.h"
#include "world/arena_file.h"
#include "world/core/world_sim.h"
#include "world/scenario_options.h"

namespace {

using swarm::agent::StepInput;

// The world's frames for one robot as the agent's step inputs (what agent_node's adapter does
// with a swarm/sensor_frame), the other robots' true positions standing in for their estimates.
std::vector<StepInput> MakeInputs(const swarm::config::Scenario& scenario,
                                  const swarm::world::Arena& arena, int robot_id, int steps) {
  const swarm::world::WorldOptions options = swarm::world::WorldOptionsFromScenario(scenario);
  swarm::world::WorldSim sim(arena, swarm::world::RobotSpecsFromScenario(scenario), options);
  size_t index = 0;
  while (index < sim.robots().size() && sim.robots()[index].id != robot_id) ++index;
  if (index == sim.robots().size()) return {};
  const double angle_min = swarm::world::LidarBeamAngle(options.lidar, 0);
  const double increment = swarm::world::LidarBeamAngle(options.lidar, 1) - angle_min;
  std::vector<StepInput> inputs;
  inputs.reserve(static_cast<size_t>(steps));
  double left = 0.0, right = 0.0;
  for (int step = 0; step < steps; ++step) {
    const swarm::world::SensorFrame frame = sim.Step()[index];
    StepInput input;
    input.step = frame.step;
    input.stamp_s = frame.stamp_s;
    input.odometry = {frame.encoder_left_rad - left, frame.encoder_right_rad - right};
    left = frame.encoder_left_rad;
    right = frame.encoder_right_rad;
    input.imu_yaw_rad = frame.imu_yaw_rad;
    input.scan.angle_min_rad = angle_min;
    input.scan.angle_increment_rad = increment;
    input.scan.ranges_m = frame.lidar_ranges_m;
    if (frame.has_peer_fix) {
      input.peer_fix_xy_m = frame.peer_fix_xy_m;
      input.peer_fix_sigma_m = frame.peer_fix_sigma_m;
    }
    for (size_t other = 0; other < sim.true_poses().size(); ++other) {
      if (other != index) input.peer_positions_m.push_back(sim.true_poses()[other].head<2>());
    }
    inputs.push_back(std::move(input));
  }
  return inputs;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path = std::string(SWARM_SOURCE_DIR) + "/scenarios/paper.pbtxt";
  std::string mode_name = "greedy";
  int robot_id = 1;
  int steps = 1875;  // 60 s of the paper's 32 ms steps
  swarm::FlagSet flags("agent_step_bench", "Per-step cost of the agent pipeline (no DDS).");
  flags.Add("--scenario", &scenario_path, "scenario file");
  flags.Add("--robot", &robot_id, "robot whose frames are processed");
  flags.Add("--steps", &steps, "steps to process (> 0)");
  flags.Add("--mode", &mode_name, "odometry | imu | greedy");
  if (flags.Parse(argc, argv) != swarm::FlagSet::Outcome::kOk || steps <= 0) {
    std::fprintf(stderr, "%s\n%s", flags.error().c_str(), flags.Help().c_str());
    return 2;
  }
  const auto loaded = swarm::config::LoadScenario(scenario_path);
  if (!loaded.scenario) {
    std::fprintf(stderr, "%s\n", loaded.error.c_str());
    return 2;
  }
  const auto arena = swarm::world::LoadScenarioArena(*loaded.scenario, scenario_path);
  auto mode = swarm::ParseMode(mode_name);
  if (mode && !swarm::IsAgentMode(*mode)) mode.reset();
  if (!arena.arena || !mode) {
    std::fprintf(stderr, "agent_step_bench: %s\n", arena.arena ? "unknown --mode" : arena.error.c_str());
    return 2;
  }
  const std::vector<StepInput> inputs = MakeInputs(*loaded.scenario, *arena.arena, robot_id, steps);
  if (inputs.empty()) {
    std::fprintf(stderr, "agent_step_bench: no robot %d in %s\n", robot_id, scenario_path.c_str());
    return 2;
  }
  swarm::config::Robot start;
  for (const auto& robot : loaded.scenario->robot()) {
    if (robot.id() == robot_id) start = robot;
  }
  swarm::agent::AgentPipeline pipeline(
      swarm::agent::PipelineOptionsFromScenario(*loaded.scenario, *mode),
      swarm::config::ToPose2(start.start()),
      swarm::agent::StartCovarianceFromScenario(*loaded.scenario, start));

  std::vector<double> step_us;
  step_us.reserve(inputs.size());
  for (const StepInput& input : inputs) {
    const auto begin = std::chrono::steady_clock::now();
    pipeline.Process(input);
    step_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - begin).count());
  }
  double total_us = 0.0;
  for (double us : step_us) total_us += us;
  std::sort(step_us.begin(), step_us.end());
  const auto at = [&](double q) { return step_us[static_cast<size_t>(q * static_cast<double>(step_us.size() - 1))]; };
  std::printf("agent_step_bench: robot %d, mode %s, %zu steps: mean %.1f us, median %.1f us, "
              "p99 %.1f us, max %.1f us per step; %lld scans mapped, %lld skipped (turning)\n",
              robot_id, mode_name.c_str(), step_us.size(), total_us / static_cast<double>(step_us.size()),
              at(0.5), at(0.99), step_us.back(),
              static_cast<long long>(pipeline.totals().scans_inserted),
              static_cast<long long>(pipeline.totals().scans_skipped_turning));
  std::printf("agent_step_bench: final pose (%.3f, %.3f, %.3f), map %d x %d cells\n",
              pipeline.pose()[swarm::kX], pipeline.pose()[swarm::kY], pipeline.pose()[swarm::kTheta],
              pipeline.grid().width(), pipeline.grid().height());
  return 0;
}
