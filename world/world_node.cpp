#include "world/world_node.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <thread>

#include "common/config/scenario_loader.h"
#include "common/dds/lifecycle.h"
#include "common/dds/lockstep_gate.h"
#include "common/dds/sample_helpers.h"
#include "common/dds/stepping_io.h"
#include "common/dds/topics.h"
#include "common/dds/waitset.h"
#include "common/process/exit_codes.h"
#include "common/process/stop_signal.h"
#include "world/arena_file.h"
#include "world/core/world_sim.h"
#include "world/scenario_options.h"

namespace swarm::world {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;


void Publish(const dds::SteppingIo& io, const SensorFrame& frame, const LidarOptions& lidar,
             const Pose2& truth) {
  swarm_msg_SensorFrame msg{};
  msg.robot_id = frame.robot_id;
  msg.step = frame.step;
  msg.stamp_s = frame.stamp_s;
  msg.encoder_left_rad = frame.encoder_left_rad;
  msg.encoder_right_rad = frame.encoder_right_rad;
  msg.imu_yaw_rad = frame.imu_yaw_rad;
  msg.lidar_angle_min_rad = LidarBeamAngle(lidar, 0);
  msg.lidar_angle_increment_rad = LidarBeamAngle(lidar, 1) - LidarBeamAngle(lidar, 0);
  dds::BorrowSequence(msg.lidar_ranges_m, frame.lidar_ranges_m);
  msg.has_peer_fix = frame.has_peer_fix;
  msg.peer_fix_x_m = frame.peer_fix_xy_m.x();
  msg.peer_fix_y_m = frame.peer_fix_xy_m.y();
  msg.peer_fix_sigma_m = frame.peer_fix_sigma_m;
  std::vector<swarm_msg_PeerSighting> sightings;
  for (const PeerSighting& sighting : frame.sightings) {
    sightings.push_back({sighting.target_id, sighting.range_m, sighting.bearing_rad});
  }
  dds::BorrowSequence(msg.sightings, sightings);
  io.frames.at(frame.robot_id)->Write(msg);

  swarm_msg_GroundTruth truth_msg{};
  truth_msg.robot_id = frame.robot_id;
  truth_msg.step = frame.step;
  truth_msg.stamp_s = frame.stamp_s;
  truth_msg.x_m = truth[kX];
  truth_msg.y_m = truth[kY];
  truth_msg.theta_rad = truth[kTheta];
  io.truths.Write(truth_msg);
}

// Publishes every step's frames and truths until the trial's end or a stop; returns the last
// step published. Lockstep waits for every live agent's report of a step before the next;
// otherwise steps are paced at timing.rate times real time. The next step does not depend on
// the agents (the autopilot drives on the world's own data), so it is computed while they work
// on this one; it is published only after.
int64_t RunSteps(dds::SteppingIo& io, WorldSim& sim, dds::LockstepGate& gate,
                 const config::Scenario& scenario, const WorldOptions& world_options,
                 bool progress, Clock::time_point wall_start) {
  const bool lockstep = scenario.timing().pacing() == config::Timing::LOCKSTEP;
  const double step_s = world_options.step_s;
  const auto total_steps = static_cast<int64_t>(std::llround(scenario.duration_s() / step_s));
  auto next_progress = wall_start;
  std::vector<SensorFrame> frames = sim.initial_frames();
  std::vector<Pose2> truths = sim.true_poses();
  int64_t published_step = 0;
  for (int64_t step = 0;; ++step) {
    published_step = step;
    for (size_t i = 0; i < frames.size(); ++i) {
      Publish(io, frames[i], world_options.lidar, truths[i]);
    }
    const bool last = step >= total_steps;
    std::vector<SensorFrame> next_frames;
    if (!last) next_frames = sim.Step();
    if (lockstep) {
      gate.AwaitStep(step, scenario.timing().stall_timeout_s());
    } else {
      const auto due = wall_start + Seconds(static_cast<double>(step + 1) * step_s /
                                            scenario.timing().rate());
      std::this_thread::sleep_until(due);
      gate.Drain();
    }
    if (progress && Clock::now() >= next_progress) {
      std::printf("PROGRESS %.3f %.3f %.3f\n", static_cast<double>(step) * step_s, scenario.duration_s(),
                  Seconds(Clock::now() - wall_start).count());
      std::fflush(stdout);
      next_progress += std::chrono::milliseconds(500);
    }
    if (StopRequested() || last) break;
    frames = std::move(next_frames);
    truths = sim.true_poses();
  }
  return published_step;
}

// Says goodbye (finished, or failed when `interrupted`), waits briefly for the last samples to be
// acknowledged and logs the run's pace.
void Finish(dds::SteppingIo& io, const dds::LockstepGate& gate,
            const config::Scenario& scenario, double step_s, int64_t published_step,
            bool interrupted, bool progress, Clock::time_point wall_start) {
  io.SayGoodbye(interrupted, published_step, static_cast<double>(published_step) * step_s,
                scenario.duration_s());
  const double wall_s = Seconds(Clock::now() - wall_start).count();
  if (progress) {
    std::printf("PROGRESS %.3f %.3f %.3f\n", static_cast<double>(published_step) * step_s,
                scenario.duration_s(), wall_s);
  }
  spdlog::info("world: {} steps ({:.1f} s simulated) in {:.2f} s wall ({:.0f}x real time), {} of "
               "{} agents alive at the end",
               published_step, static_cast<double>(published_step) * step_s, wall_s,
               static_cast<double>(published_step) * step_s / std::max(wall_s, 1e-9),
               gate.alive_count(), gate.agent_count());
}

}  // namespace

int RunWorldNode(const WorldNodeOptions& options) {
  const config::ScenarioLoadResult loaded = config::LoadScenario(options.scenario_path);
  if (!loaded.scenario) {
    spdlog::error("{}", loaded.error);
    return kExitBadInput;
  }
  const config::Scenario& scenario = *loaded.scenario;
  const ArenaParseResult arena = LoadScenarioArena(scenario, options.scenario_path);
  if (!arena.arena) {
    spdlog::error("{}", arena.error);
    return kExitBadInput;
  }
  WorldOptions world_options = WorldOptionsFromScenario(scenario);
  world_options.threads = options.threads;
  const std::vector<RobotSpec> robots = RobotSpecsFromScenario(scenario);
  if (const std::string error = ValidateWorldOptions(world_options, *arena.arena, robots);
      !error.empty()) {
    spdlog::error("{}: {}", options.scenario_path, error);
    return kExitBadInput;
  }
  WorldSim sim(*arena.arena, robots, world_options);
  spdlog::info("world: scenario '{}', {} robots, {:.0f} s, seed {}, run '{}'", scenario.name(),
               robots.size(), scenario.duration_s(), scenario.seed(), options.run_id);

  std::vector<int> robot_ids;
  for (const RobotSpec& robot : robots) robot_ids.push_back(robot.id);
  dds::SteppingIo io(options.dds_config, options.run_id, robot_ids);
  dds::LockstepGate gate("world", robot_ids, io.estimates, io.statuses, io.waitset);
  dds::PublishStatus(io.status, swarm_msg_ROLE_WORLD, -1, swarm_msg_STATE_READY, -1, 0.0,
                     scenario.duration_s());
  const auto matched = [&](int ready) { return io.Reaches(ready, options.expected_monitors); };
  if (!gate.AwaitStartup(matched, options.expected_monitors,
                         scenario.timing().startup_timeout_s())) {
    spdlog::error("world: no agent became ready within {:.0f} s (run '{}')",
                  scenario.timing().startup_timeout_s(), options.run_id);
    dds::PublishStatus(io.status, swarm_msg_ROLE_WORLD, -1, swarm_msg_STATE_FAILED, -1, 0.0);
    return StopRequested() ? kExitInterrupted : kExitTimeout;
  }

  const auto wall_start = Clock::now();
  const int64_t published_step =
      RunSteps(io, sim, gate, scenario, world_options, options.progress, wall_start);
  const bool interrupted = StopRequested();
  Finish(io, gate, scenario, world_options.step_s, published_step, interrupted, options.progress,
         wall_start);
  return interrupted ? kExitInterrupted : kExitOk;
}

}  // namespace swarm::world
