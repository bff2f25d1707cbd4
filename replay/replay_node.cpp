#include "replay/replay_node.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <thread>

#include "common/config/scenario_loader.h"
#include "common/dds/lifecycle.h"
#include "common/dds/sample_helpers.h"
#include "common/dds/topics.h"
#include "common/dds/waitset.h"
#include "common/process/exit_codes.h"
#include "common/process/stop_signal.h"
#include "replay/scenario_options.h"

namespace swarm::replay {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

// The DDS side: one frame writer per robot, the truth, estimates ("step done") and lifecycle.
struct ReplayIo {
  ReplayIo(const ReplayNodeOptions& options, const ReplayTimeline& timeline)
      : participant(dds::kDomainId, options.dds_config, options.run_id),
        truth_topic(participant),
        estimate_topic(participant),
        status_topic(participant),
        truths(participant, truth_topic),
        status(participant, status_topic),
        estimates(participant, estimate_topic),
        statuses(participant, status_topic),
        waitset(participant) {
    waitset.AttachReader(estimates.handle());
    waitset.AttachReader(statuses.handle());
    for (const ReplayRobot& robot : timeline.robots) {
      frame_topics.push_back(
          std::make_unique<dds::Topic<swarm_msg_SensorFrame>>(participant, robot.id));
      frames[robot.id] =
          std::make_unique<dds::Writer<swarm_msg_SensorFrame>>(participant, *frame_topics.back());
    }
  }
  int MatchedAgents() const {
    int matched = 0;
    for (const auto& [id, writer] : frames) matched += writer->MatchedReaders() > 0 ? 1 : 0;
    return matched;
  }
  dds::Participant participant;
  dds::Topic<swarm_msg_GroundTruth> truth_topic;
  dds::Topic<swarm_msg_PoseEstimate> estimate_topic;
  dds::Topic<swarm_msg_ProcessStatus> status_topic;
  dds::Writer<swarm_msg_GroundTruth> truths;
  dds::Writer<swarm_msg_ProcessStatus> status;
  dds::Reader<swarm_msg_PoseEstimate> estimates;
  dds::Reader<swarm_msg_ProcessStatus> statuses;
  dds::WaitSet waitset;
  // Declared last: destroyed before the participant that owns them.
  std::vector<std::unique_ptr<dds::Topic<swarm_msg_SensorFrame>>> frame_topics;
  std::map<int, std::unique_ptr<dds::Writer<swarm_msg_SensorFrame>>> frames;
};

struct AgentLiveness {
  int64_t last_reported_step = -1;
  bool ready = false;
  bool alive = true;
};

void Publish(const ReplayIo& io, int robot_id, const ReplayFrame& frame) {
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

void DrainReports(ReplayIo& io, std::map<int, AgentLiveness>& agents, int* monitors_ready) {
  io.estimates.TakeEach([&](const swarm_msg_PoseEstimate& estimate) {
    auto it = agents.find(estimate.robot_id);
    if (it == agents.end()) return;
    if (!it->second.alive) {
      spdlog::info("replay: agent {} is back at step {}", estimate.robot_id, estimate.step);
      it->second.alive = true;
    }
    it->second.last_reported_step = std::max(it->second.last_reported_step, estimate.step);
  });
  io.statuses.TakeEach([&](const swarm_msg_ProcessStatus& status) {
    if (status.role == swarm_msg_ROLE_MONITOR && status.state == swarm_msg_STATE_READY) {
      ++*monitors_ready;
    }
    if (status.role != swarm_msg_ROLE_AGENT) return;
    auto it = agents.find(status.robot_id);
    if (it == agents.end()) return;
    if (status.state == swarm_msg_STATE_READY) it->second.ready = true;
    if (status.state == swarm_msg_STATE_FAILED || status.state == swarm_msg_STATE_FINISHED) {
      if (it->second.alive) spdlog::warn("replay: agent {} left the run", status.robot_id);
      it->second.alive = false;
    }
  });
}

// As the world's: every agent and monitor ready and matched, or the startup timeout.
bool AwaitStartup(ReplayIo& io, std::map<int, AgentLiveness>& agents, int expected_monitors,
                  double timeout_s) {
  int monitors_ready = 0;
  const auto deadline = Clock::now() + Seconds(timeout_s);
  while (!StopRequested()) {
    DrainReports(io, agents, &monitors_ready);
    int ready = 0;
    for (const auto& [id, agent] : agents) ready += agent.ready ? 1 : 0;
    const bool matched =
        io.MatchedAgents() >= ready && io.truths.MatchedReaders() >= expected_monitors;
    if (ready == static_cast<int>(agents.size()) && monitors_ready >= expected_monitors &&
        matched) {
      return true;
    }
    if (Clock::now() > deadline) {
      for (auto& [id, agent] : agents) {
        if (!agent.ready) {
          spdlog::warn("replay: agent {} not ready after {:.0f} s; starting without it", id,
                       timeout_s);
          agent.alive = false;
        }
      }
      return ready > 0;
    }
    io.waitset.Wait(std::chrono::milliseconds(50));
  }
  return false;
}

// Lockstep: until every live agent reported `step`; one silent for `stall_timeout_s` is dead.
void AwaitStep(ReplayIo& io, std::map<int, AgentLiveness>& agents, int64_t step,
               double stall_timeout_s) {
  int ignored_monitors = 0;
  const auto deadline = Clock::now() + Seconds(stall_timeout_s);
  while (!StopRequested()) {
    DrainReports(io, agents, &ignored_monitors);
    bool all_done = true;
    for (const auto& [id, agent] : agents) {
      if (agent.alive && agent.last_reported_step < step) all_done = false;
    }
    if (all_done) return;
    if (Clock::now() > deadline) {
      for (auto& [id, agent] : agents) {
        if (agent.alive && agent.last_reported_step < step) {
          spdlog::warn("replay: agent {} stalled: no estimate for step {} within {:.1f} s; "
                       "going on without it", id, step, stall_timeout_s);
          agent.alive = false;
        }
      }
      return;
    }
    io.waitset.Wait(std::chrono::milliseconds(20));
  }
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

  ReplayIo io(options, timeline);
  std::map<int, AgentLiveness> agents;
  for (const ReplayRobot& robot : timeline.robots) agents[robot.id] = AgentLiveness{};
  const double duration_s = timeline.duration_s();
  dds::PublishStatus(io.status, swarm_msg_ROLE_WORLD, -1, swarm_msg_STATE_READY, -1, 0.0,
                     duration_s);
  if (!AwaitStartup(io, agents, options.expected_monitors, scenario.timing().startup_timeout_s())) {
    spdlog::error("replay: no agent became ready within {:.0f} s (run '{}')",
                  scenario.timing().startup_timeout_s(), options.run_id);
    dds::PublishStatus(io.status, swarm_msg_ROLE_WORLD, -1, swarm_msg_STATE_FAILED, -1, 0.0);
    return StopRequested() ? kExitInterrupted : kExitTimeout;
  }

  const bool lockstep = scenario.timing().pacing() == config::Timing::LOCKSTEP;
  const double step_s = timeline.step_s;
  const auto wall_start = Clock::now();
  auto next_progress = wall_start;
  int monitors_ignored = 0;
  int64_t published_step = 0;
  for (int64_t step = 0; step <= timeline.last_step; ++step) {
    published_step = step;
    for (const ReplayRobot& robot : timeline.robots) {
      Publish(io, robot.id, robot.frames[static_cast<size_t>(step)]);
    }
    if (lockstep) {
      AwaitStep(io, agents, step, scenario.timing().stall_timeout_s());
    } else {
      const auto due = wall_start + Seconds(static_cast<double>(step + 1) * step_s /
                                            scenario.timing().rate());
      std::this_thread::sleep_until(due);
      DrainReports(io, agents, &monitors_ignored);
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
  dds::PublishStatus(io.status, swarm_msg_ROLE_WORLD, -1,
                     interrupted ? swarm_msg_STATE_FAILED : swarm_msg_STATE_FINISHED,
                     published_step, static_cast<double>(published_step) * step_s, duration_s);
  for (const auto& [id, writer] : io.frames) writer->WaitForAcks(std::chrono::seconds(5));
  io.truths.WaitForAcks(std::chrono::seconds(5));
  io.status.WaitForAcks(std::chrono::seconds(2));
  const double wall_s = Seconds(Clock::now() - wall_start).count();
  if (options.progress) {
    std::printf("PROGRESS %.3f %.3f %.3f\n", static_cast<double>(published_step) * step_s,
                duration_s, wall_s);
  }
  int alive = 0;
  for (const auto& [id, agent] : agents) alive += agent.alive ? 1 : 0;
  spdlog::info("replay: {} steps ({:.1f} s of the dataset) in {:.2f} s wall ({:.0f}x real "
               "time), {} of {} agents alive at the end", published_step,
               static_cast<double>(published_step) * step_s, wall_s,
               static_cast<double>(published_step) * step_s / std::max(wall_s, 1e-9), alive,
               agents.size());
  return interrupted ? kExitInterrupted : kExitOk;
}

}  // namespace swarm::replay
