#include "monitor/monitor_node.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "common/config/scenario_loader.h"
#include "common/dds/lifecycle.h"
#include "common/dds/sample_helpers.h"
#include "common/dds/topics.h"
#include "common/dds/waitset.h"
#include "common/process/exit_codes.h"
#include "common/process/stop_signal.h"
#include "monitor/comms_ledger.h"
#include "monitor/core/error_tracker.h"
#include "monitor/recorder.h"
#include "monitor/run_outputs.h"
#include "world/core/arena.h"

namespace swarm::monitor {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

Pose2 PoseOf(double x, double y, double theta) { return Pose2(x, y, theta); }

// The recording of this mode (null with --no-record or when it cannot be opened: the trial's
// scoring goes on, the failure is logged).
std::unique_ptr<Recorder> OpenRecorder(const MonitorNodeOptions& options,
                                       const config::Scenario& scenario,
                                       const std::string& scenario_dir, int scan_robot_id,
                                       const ErrorTracker& tracker) {
  if (!options.record) return nullptr;
  RecorderOptions recording;
  recording.path = options.out_dir + "/recording.mcap";
  recording.scenario = scenario.name();
  recording.mode = options.mode;
  recording.seed = scenario.seed();
  recording.scan_robot_id = scan_robot_id;
  recording.step_s = scenario.timing().step_s();
  const world::ArenaParseResult arena = world::LoadArenaCsv(config::ArenaPath(scenario, scenario_dir));
  if (arena.arena) {
    for (const world::Segment& wall : arena.arena->AllSegments()) {
      recording.walls.emplace_back(wall.a, wall.b);
    }
  } else {
    spdlog::warn("monitor: recording without walls: {}", arena.error);
  }
  std::string error;
  std::unique_ptr<Recorder> recorder = Recorder::Open(recording, &tracker, &error);
  if (!recorder) spdlog::error("monitor: no recording: {}", error);
  return recorder;
}

}  // namespace

int RunMonitorNode(const MonitorNodeOptions& options) {
  const config::ScenarioLoadResult loaded = config::LoadScenario(options.scenario_path);
  if (!loaded.scenario) {
    spdlog::error("{}", loaded.error);
    return kExitBadInput;
  }
  const config::Scenario& scenario = *loaded.scenario;
  std::error_code fs_error;
  std::filesystem::create_directories(options.out_dir, fs_error);
  if (fs_error) {
    spdlog::error("{}: cannot create output folder: {}", options.out_dir, fs_error.message());
    return kExitRuntimeError;
  }
  const int robot_count = scenario.robot_size();

  dds::Participant participant(dds::kDomainId, options.dds_config, options.run_id);
  dds::Topic<swarm_msg_GroundTruth> truth_topic(participant);
  dds::Topic<swarm_msg_PoseEstimate> estimate_topic(participant);
  dds::Topic<swarm_msg_OccupancyMap> map_topic(participant);
  dds::Topic<swarm_msg_ProcessStatus> status_topic(participant);
  dds::Reader<swarm_msg_GroundTruth> truths(participant, truth_topic);
  dds::Reader<swarm_msg_PoseEstimate> estimates(participant, estimate_topic);
  dds::Reader<swarm_msg_OccupancyMap> maps(participant, map_topic);
  dds::Reader<swarm_msg_ProcessStatus> statuses(participant, status_topic);
  dds::Topic<swarm_msg_CommsStats> comms_topic(participant);
  dds::Reader<swarm_msg_CommsStats> comms_stats(participant, comms_topic);
  CommsLedger comms;
  dds::Writer<swarm_msg_ProcessStatus> status(participant, status_topic);
  // The recorded robot's sensor frames (LiDAR, peer fixes): only read when recording.
  const int scan_robot_id = options.record_robot_id > 0 || robot_count == 0
                                ? options.record_robot_id
                                : scenario.robot(0).id();
  std::optional<dds::Topic<swarm_msg_SensorFrame>> frame_topic;
  std::optional<dds::Reader<swarm_msg_SensorFrame>> frames;
  // Every agent's peer detections, drawn between the robots: also only when recording.
  std::optional<dds::Topic<swarm_msg_PeerDetection>> detection_topic;
  std::optional<dds::Reader<swarm_msg_PeerDetection>> detections;
  if (options.record) {
    frame_topic.emplace(participant, scan_robot_id);
    frames.emplace(participant, *frame_topic);
    detection_topic.emplace(participant);
    detections.emplace(participant, *detection_topic);
  }
  dds::WaitSet waitset(participant);
  if (frames) waitset.AttachReader(frames->handle());
  if (detections) waitset.AttachReader(detections->handle());
  waitset.AttachReader(truths.handle());
  waitset.AttachReader(estimates.handle());
  waitset.AttachReader(maps.handle());
  waitset.AttachReader(statuses.handle());

  // Ready only once the agents' estimate writers are matched: nothing they publish is lost.
  const auto startup_deadline = Clock::now() + Seconds(scenario.timing().startup_timeout_s());
  while (estimates.MatchedWriters() < robot_count && Clock::now() < startup_deadline &&
         !StopRequested()) {
    waitset.Wait(std::chrono::milliseconds(20));
  }
  dds::PublishStatus(status, swarm_msg_ROLE_MONITOR, -1, swarm_msg_STATE_READY, -1, 0.0);

  ErrorTracker tracker(scenario.timing().step_s(), scenario.timing().sample_rate_hz());
  std::unique_ptr<Recorder> recorder =
      OpenRecorder(options, scenario, loaded.directory, scan_robot_id, tracker);
  std::map<int, ReceivedMap> latest_maps;
  std::set<int> agents_done;
  int64_t final_step = -1;
  double sim_time_s = 0.0;
  const auto wall_start = Clock::now();
  auto last_data = Clock::now();
  auto finished_at = Clock::time_point::max();
  int exit_code = kExitOk;

  const auto all_estimates_in = [&] {
    for (const auto& [id, step] : tracker.last_estimate_step()) {
      if (step < final_step && !agents_done.count(id)) return false;
    }
    return true;
  };

  while (true) {
    if (StopRequested()) {
      exit_code = kExitInterrupted;
      break;
    }
    waitset.Wait(std::chrono::milliseconds(100));
    int received = 0;
    received += truths.TakeEach([&](const swarm_msg_GroundTruth& t) {
      tracker.AddTruth(t.robot_id, t.step, t.stamp_s, PoseOf(t.x_m, t.y_m, t.theta_rad));
      if (recorder) recorder->OnTruth(t);
    });
    received += estimates.TakeEach([&](const swarm_msg_PoseEstimate& e) {
      tracker.AddEstimate(e.robot_id, e.step, e.stamp_s, PoseOf(e.x_m, e.y_m, e.theta_rad),
                          dds::CovarianceFromMsg(e.covariance), e.fused_total, e.gated_total, e.rejected_total);
      if (recorder) recorder->OnEstimate(e);
    });
    maps.TakeEach([&](const swarm_msg_OccupancyMap& m) {
      const size_t cells = static_cast<size_t>(m.width_cells) * static_cast<size_t>(m.height_cells);
      if (m.width_cells <= 0 || m.height_cells <= 0 || m.confidence._length != cells) {
        spdlog::warn("monitor: map of robot {} rejected: {} cells for {}x{}", m.robot_id,
                     m.confidence._length, m.width_cells, m.height_cells);
        return;
      }
      ReceivedMap& map = latest_maps[m.robot_id];
      map.width = m.width_cells;
      map.height = m.height_cells;
      map.occupied_threshold = m.occupied_threshold;
      map.confidence.assign(m.confidence._buffer, m.confidence._buffer + cells);
      if (recorder) recorder->OnMap(m);
    });
    comms_stats.TakeEach([&](const swarm_msg_CommsStats& c) { comms.Add(c); });
    if (frames) {
      frames->TakeEach([&](const swarm_msg_SensorFrame& f) {
        if (recorder) recorder->OnSensorFrame(f);
      });
    }
    if (detections) {
      detections->TakeEach([&](const swarm_msg_PeerDetection& d) {
        if (recorder) recorder->OnPeerDetection(d);
      });
    }
    if (recorder) recorder->OnErrorRows(tracker.rows());
    statuses.TakeEach([&](const swarm_msg_ProcessStatus& s) {
      if (s.role == swarm_msg_ROLE_WORLD &&
          (s.state == swarm_msg_STATE_FINISHED || s.state == swarm_msg_STATE_FAILED)) {
        if (final_step < 0) finished_at = Clock::now();
        final_step = s.step;
        sim_time_s = s.sim_time_s;
      }
      if (s.role == swarm_msg_ROLE_AGENT &&
          (s.state == swarm_msg_STATE_FINISHED || s.state == swarm_msg_STATE_FAILED)) {
        agents_done.insert(s.robot_id);
      }
    });
    if (received > 0) last_data = Clock::now();
    if (final_step >= 0) {
      const bool agents_final = static_cast<int>(agents_done.size()) >= robot_count;
      const double since_finish = Seconds(Clock::now() - finished_at).count();
      const double since_data = Seconds(Clock::now() - last_data).count();
      // Done once every agent said goodbye (final maps come before that) and every estimate
      // is in; bounded in case an agent died.
      if ((agents_final && all_estimates_in()) || (since_finish > 10.0 && since_data > 2.0)) break;
    }
  }

  // An agent's last counters come just before its goodbye: take them after the loop too.
  comms_stats.TakeEach([&](const swarm_msg_CommsStats& c) { comms.Add(c); });
  if (recorder) {
    const uint64_t messages = recorder->message_count();
    if (const std::string error = recorder->Close(); !error.empty()) {
      spdlog::error("monitor: recording: {}", error);
      exit_code = kExitRuntimeError;
    } else {
      spdlog::info("monitor [{}] recording.mcap: {} messages, {:.1f} MB", options.mode, messages,
                   static_cast<double>(recorder->bytes_written()) / 1e6);
    }
  }

  TrialFacts facts;
  facts.scenario = scenario.name();
  facts.mode = options.mode;
  facts.seed = scenario.seed();
  facts.duration_s = scenario.duration_s();
  facts.final_step = final_step;
  facts.sim_time_s = sim_time_s;
  facts.wall_s = Seconds(finished_at == Clock::time_point::max() ? Clock::now() - wall_start
                                                                 : finished_at - wall_start)
                     .count();
  facts.last_estimate_step = tracker.last_estimate_step();
  for (const config::Robot& robot : scenario.robot()) {
    facts.anchor[robot.id()] = robot.anchor() == config::Robot::BEACON;
  }
  const auto stats = tracker.Stats();
  for (const std::string& error : {WriteErrorLog(options.out_dir, tracker.rows()),
                                   WriteMetrics(options.out_dir, facts, stats),
                                   comms.Write(options.out_dir)}) {
    if (!error.empty()) {
      spdlog::error("{}", error);
      exit_code = kExitRuntimeError;
    }
  }
  for (const auto& [id, map] : latest_maps) {
    if (const std::string error = WriteMapPng(options.out_dir, id, map); !error.empty()) {
      spdlog::error("{}", error);
      exit_code = kExitRuntimeError;
    }
  }
  for (const auto& [id, s] : stats) {
    spdlog::info("monitor [{}] robot {}: peak {:.3f} m, rmse {:.3f} m, final {:.3f} m, {} samples "
                 "scored, {} without truth", options.mode, id, s.peak_m, s.rmse_m, s.final_m,
                 s.samples, s.unscored_samples);
  }
  if (final_step < 0 && exit_code == kExitOk) exit_code = kExitRuntimeError;
  dds::PublishStatus(status, swarm_msg_ROLE_MONITOR, -1,
                     exit_code == kExitOk ? swarm_msg_STATE_FINISHED : swarm_msg_STATE_FAILED,
                     final_step, sim_time_s);
  status.WaitForAcks(std::chrono::seconds(1));
  return exit_code;
}

}  // namespace swarm::monitor
