#include "replay/replay_node.h"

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
#include "replay/scenario_options.h"

namespace swarm::replay {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;


void Publish(const dds::SteppingIo& io, int robot_id, const ReplayFrame& frame) {
  swarm_msg_SensorFrame msg{};
  msg.robot_id = robot_id;
  msg.step = frame.step;
  msg.stamp_s = frame.stamp_s;
  msg.odometry_kind = swarm_msg_ODOMETRY_VELOCITY;
  msg.velocity_m_s = frame.velocity_m_s;
  msg.turn_rate_rad_s = frame.turn_rate_rad_s;
  msg.velocity_interval_s = frame.interval_s;
  msg.no_imu = true;
  std::vector<swarm_msg_PeerSighting> robots;
  for (const ReplaySighting& s : frame.robots) robots.push_back({s.subject, s.range_m, s.bearing_rad});
  std::vector<swarm_msg_LandmarkSighting> landmarks;
  for (const ReplaySighting& s : frame.landmarks) {
    landmarks.push_back({s.subject, s.range_m, s.bearing_rad});
  }
  dds::BorrowSequence(msg.sightings, robots);
  dds::BorrowSequence(msg.landmark_sightings, landmarks);
  io.frames.at(robot_id)->Write(msg);
  if (!frame.truth) return;  // the monitor scores only where the dataset has truth
  swarm_msg_GroundTruth truth{};
  truth.robot_id = robot_id;
  truth.step = frame.step;
  truth.stamp_s = frame.stamp_s;
  truth.x_m = (*frame.truth)[kX];
  truth.y_m = (*frame.truth)[kY];
  truth.theta_rad = (*frame.truth)[kTheta];
  io.truths.Write(truth);
}

void LogTimeline(const ReplayTimeline& timeline, const std::string& path) {
  spdlog::info("replay: {}: {} robots, {} landmarks, step 0 at dataset time {:.3f} s, {} steps "
               "of {:.3f} s ({:.1f} s)", path, timeline.robots.size(), timeline.landmarks.size(),
               timeline.start_time_s, timeline.last_step + 1, timeline.step_s,
               timeline.duration_s());
  for (const ReplayRobot& robot : timeline.robots) {
    const SightingCounts& c = robot.sightings;
    spdlog::info("replay: robot {}: start ({:.3f}, {:.3f}, {:.3f}) from the truth at step 0; "
                 "first command at {:.2f} s (standing until then); truth until {:.1f} s, {} of "
                 "{} steps with truth; camera: {} landmark + {} robot readings used, left out "
                 "{} unknown barcodes, {} own barcode, {} robots not replayed, {} out of range, "
                 "{} outside the replay, {} repeated within a step",
                 robot.id, robot.start[kX], robot.start[kY], robot.start[kTheta],
                 robot.first_odometry_s, robot.truth_end_s, robot.truth_steps,
                 robot.frames.size(), c.used_landmark, c.used_robot, c.unknown_barcode,
                 c.own_barcode, c.not_replayed, c.out_of_range, c.outside_window, c.duplicate);
  }
}

}  // namespace

int RunReplayNode(const ReplayNodeOptions& options) {
  const config::ScenarioLoadResult loaded = config::LoadScenario(options.scenario_path);
  if (!loaded.scenario) {
    spdlog::error("{}", loaded.error);
    return kExitBadInput;
  }
  const config::Scenario& scenario = *loaded.scenario;
  ReplayTimeline timeline;
  if (const std::string error = LoadReplay(scenario, loaded.directory, &timeline); !error.empty()) {
    spdlog::error("{}", error);
    return kExitBadInput;
  }
  LogTimeline(timeline, DatasetPath(scenario, loaded.directory));

  std::vector<int> robot_ids;
  for (const ReplayRobot& robot : timeline.robots) robot_ids.push_back(robot.id);
  dds::SteppingIo io(options.dds_config, options.run_id, robot_ids);
  dds::LockstepGate gate("replay", robot_ids, io.estimates, io.statuses, io.waitset);
  const double duration_s = timeline.duration_s();
  dds::PublishStatus(io.status, swarm_msg_ROLE_WORLD, -1, swarm_msg_STATE_READY, -1, 0.0,
                     duration_s);
  const auto matched = [&](int ready) { return io.Reaches(ready, options.expected_monitors); };
  if (!gate.AwaitStartup(matched, options.expected_monitors,
                         scenario.timing().startup_timeout_s())) {
    spdlog::error("replay: no agent became ready within {:.0f} s (run '{}')",
                  scenario.timing().startup_timeout_s(), options.run_id);
    dds::PublishStatus(io.status, swarm_msg_ROLE_WORLD, -1, swarm_msg_STATE_FAILED, -1, 0.0);
    return StopRequested() ? kExitInterrupted : kExitTimeout;
  }

  const bool lockstep = scenario.timing().pacing() == config::Timing::LOCKSTEP;
  const double step_s = timeline.step_s;
  const auto wall_start = Clock::now();
  auto next_progress = wall_start;
  int64_t published_step = 0;
  for (int64_t step = 0; step <= timeline.last_step; ++step) {
    published_step = step;
    for (const ReplayRobot& robot : timeline.robots) {
      Publish(io, robot.id, robot.frames[static_cast<size_t>(step)]);
    }
    if (lockstep) {
      gate.AwaitStep(step, scenario.timing().stall_timeout_s());
    } else {
      const auto due = wall_start + Seconds(static_cast<double>(step + 1) * step_s /
                                            scenario.timing().rate());
      std::this_thread::sleep_until(due);
      gate.Drain();
    }
    if (options.progress && Clock::now() >= next_progress) {
      std::printf("PROGRESS %.3f %.3f %.3f\n", static_cast<double>(step) * step_s, duration_s,
                  Seconds(Clock::now() - wall_start).count());
      std::fflush(stdout);
      next_progress += std::chrono::milliseconds(500);
    }
    if (StopRequested()) break;
  }

  const bool interrupted = StopRequested();
  io.SayGoodbye(interrupted, published_step, static_cast<double>(published_step) * step_s,
                duration_s);
  const double wall_s = Seconds(Clock::now() - wall_start).count();
  if (options.progress) {
    std::printf("PROGRESS %.3f %.3f %.3f\n", static_cast<double>(published_step) * step_s,
                duration_s, wall_s);
  }
  spdlog::info("replay: {} steps ({:.1f} s of the dataset) in {:.2f} s wall ({:.0f}x real "
               "time), {} of {} agents alive at the end", published_step,
               static_cast<double>(published_step) * step_s, wall_s,
               static_cast<double>(published_step) * step_s / std::max(wall_s, 1e-9),
               gate.alive_count(), gate.agent_count());
  return interrupted ? kExitInterrupted : kExitOk;
}

}  // namespace swarm::replay
