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
#include "common/dds/topics.h"
#include "common/dds/waitset.h"
#include "common/process/exit_codes.h"
#include "common/process/stop_signal.h"
#include "monitor/comms_ledger.h"
#include "monitor/core/error_tracker.h"
#include "monitor/recorder.h"
#include "monitor/run_outputs.h"
#include "monitor/sample_adapters.h"
#include "world/arena_file.h"

namespace swarm::monitor {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

// The recording of this mode (null with --no-record or when it cannot be opened: the trial's
// scoring goes on, the failure is logged).
std::unique_ptr<Recorder> OpenRecorder(const MonitorNodeOptions& options,
                                       const config::Scenario& scenario, int scan_robot_id,
                                       const ErrorTracker& tracker) {
  if (!options.record) return nullptr;
  RecorderOptions recording;
  recording.path = options.out_dir + "/recording.mcap";
  recording.scenario = scenario.name();
  recording.mode = options.mode;
  recording.seed = scenario.seed();
  recording.scan_robot_id = scan_robot_id;
  recording.step_s = scenario.timing().step_s();
  const world::ArenaParseResult arena = world::LoadScenarioArena(scenario, options.scenario_path);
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

// The monitor's DDS entities: readers of everything it scores or records, and its status.
// The recorded robot's sensor frames and every agent's peer detections are read only when
// recording.
struct MonitorIo {
  MonitorIo(const MonitorNodeOptions& options, int scan_robot_id)
      : participant(dds::kDomainId, options.dds_config, options.run_id),
        truth_topic(participant),
        estimate_topic(participant),
        map_topic(participant),
        status_topic(participant),
        truths(participant, truth_topic),
        estimates(participant, estimate_topic),
        maps(participant, map_topic),
        statuses(participant, status_topic),
        comms_topic(participant),
        comms_stats(participant, comms_topic),
        status(participant, status_topic),
        waitset(participant) {
    if (options.record) {
      frame_topic.emplace(participant, scan_robot_id);
      frames.emplace(participant, *frame_topic);
      detection_topic.emplace(participant);
      detections.emplace(participant, *detection_topic);
      waitset.AttachReader(frames->handle());
      waitset.AttachReader(detections->handle());
    }
    waitset.AttachReader(truths.handle());
    waitset.AttachReader(estimates.handle());
    waitset.AttachReader(maps.handle());
    waitset.AttachReader(statuses.handle());
  }

  dds::Participant participant;
  dds::Topic<swarm_msg_GroundTruth> truth_topic;
  dds::Topic<swarm_msg_PoseEstimate> estimate_topic;
  dds::Topic<swarm_msg_OccupancyMap> map_topic;
  dds::Topic<swarm_msg_ProcessStatus> status_topic;
  dds::Reader<swarm_msg_GroundTruth> truths;
  dds::Reader<swarm_msg_PoseEstimate> estimates;
  dds::Reader<swarm_msg_OccupancyMap> maps;
  dds::Reader<swarm_msg_ProcessStatus> statuses;
  dds::Topic<swarm_msg_CommsStats> comms_topic;
  dds::Reader<swarm_msg_CommsStats> comms_stats;
  dds::Writer<swarm_msg_ProcessStatus> status;
  std::optional<dds::Topic<swarm_msg_SensorFrame>> frame_topic;
  std::optional<dds::Reader<swarm_msg_SensorFrame>> frames;
  std::optional<dds::Topic<swarm_msg_PeerDetection>> detection_topic;
  std::optional<dds::Reader<swarm_msg_PeerDetection>> detections;
  dds::WaitSet waitset;
};

// What the monitor learns of the trial besides the scores: the newest map per robot, who said
// goodbye, and when the world finished.
struct TrialProgress {
  std::map<int, ReceivedMap> latest_maps;
  std::set<int> agents_done;
  int64_t final_step = -1;  // the world's last step, once it finished
  double sim_time_s = 0.0;
  Clock::time_point last_data = Clock::now();
  Clock::time_point finished_at = Clock::time_point::max();
};

// Whose LiDAR and peer fixes are recorded: the option, else the scenario's first robot.
int ScanRobotId(const MonitorNodeOptions& options, const config::Scenario& scenario) {
  return options.record_robot_id > 0 || scenario.robot_size() == 0 ? options.record_robot_id
                                                                    : scenario.robot(0).id();
}

// A well-formed map becomes the robot's newest (and is recorded); a malformed one is logged.
void TakeMap(MapSample sample, Recorder* recorder, TrialProgress& progress) {
  const size_t cells =
      static_cast<size_t>(sample.width_cells) * static_cast<size_t>(sample.height_cells);
  if (sample.width_cells <= 0 || sample.height_cells <= 0 || sample.confidence.size() != cells) {
    spdlog::warn("monitor: map of robot {} rejected: {} cells for {}x{}", sample.robot_id,
                 sample.confidence.size(), sample.width_cells, sample.height_cells);
    return;
  }
  if (recorder) recorder->OnMap(sample);
  ReceivedMap& map = progress.latest_maps[sample.robot_id];
  map.width = sample.width_cells;
  map.height = sample.height_cells;
  map.occupied_threshold = sample.occupied_threshold;
  map.confidence = std::move(sample.confidence);
}

void TakeStatus(const swarm_msg_ProcessStatus& s, TrialProgress& progress) {
  const bool ended = s.state == swarm_msg_STATE_FINISHED || s.state == swarm_msg_STATE_FAILED;
  if (s.role == swarm_msg_ROLE_WORLD && ended) {
    if (progress.final_step < 0) progress.finished_at = Clock::now();
    progress.final_step = s.step;
    progress.sim_time_s = s.sim_time_s;
  }
  if (s.role == swarm_msg_ROLE_AGENT && ended) progress.agents_done.insert(s.robot_id);
}

// Takes everything that arrived, converting each sample to the monitor's own types once.
// Returns how many truths and estimates came in.
int TakeSamples(MonitorIo& io, ErrorTracker& tracker, Recorder* recorder, CommsLedger& comms,
                TrialProgress& progress) {
  int received = 0;
  received += io.truths.TakeEach([&](const swarm_msg_GroundTruth& msg) {
    const TruthSample t = FromMsg(msg);
    tracker.AddTruth(t.robot_id, t.step, t.stamp_s, t.pose);
    if (recorder) recorder->OnTruth(t);
  });
  received += io.estimates.TakeEach([&](const swarm_msg_PoseEstimate& msg) {
    const EstimateSample e = FromMsg(msg);
    tracker.AddEstimate(e.robot_id, e.step, e.stamp_s, e.pose, e.covariance, e.fused_total,
                        e.gated_total, e.rejected_total);
    if (recorder) recorder->OnEstimate(e);
  });
  io.maps.TakeEach(
      [&](const swarm_msg_OccupancyMap& msg) { TakeMap(FromMsg(msg), recorder, progress); });
  io.comms_stats.TakeEach([&](const swarm_msg_CommsStats& c) { comms.Add(c); });
  if (io.frames) {
    io.frames->TakeEach([&](const swarm_msg_SensorFrame& msg) {
      if (recorder) recorder->OnSensorFrame(FromMsg(msg));
    });
  }
  if (io.detections) {
    io.detections->TakeEach([&](const swarm_msg_PeerDetection& msg) {
      if (recorder) recorder->OnPeerDetection(FromMsg(msg));
    });
  }
  if (recorder) recorder->OnErrorRows(tracker.rows());
  io.statuses.TakeEach([&](const swarm_msg_ProcessStatus& s) { TakeStatus(s, progress); });
  return received;
}

// Done once the world finished, every agent said goodbye (final maps come before that) and
// every estimate is in; bounded in case an agent died.
bool TrialDone(const TrialProgress& progress, const ErrorTracker& tracker, int robot_count) {
  if (progress.final_step < 0) return false;
  bool all_estimates_in = true;
  for (const auto& [id, step] : tracker.last_estimate_step()) {
    if (step < progress.final_step && !progress.agents_done.count(id)) all_estimates_in = false;
  }
  const bool agents_final = static_cast<int>(progress.agents_done.size()) >= robot_count;
  const double since_finish = Seconds(Clock::now() - progress.finished_at).count();
  const double since_data = Seconds(Clock::now() - progress.last_data).count();
  return (agents_final && all_estimates_in) || (since_finish > 10.0 && since_data > 2.0);
}

// Closes the recording; returns the exit code it implies.
int CloseRecording(Recorder& recorder, const std::string& mode) {
  const uint64_t messages = recorder.message_count();
  if (const std::string error = recorder.Close(); !error.empty()) {
    spdlog::error("monitor: recording: {}", error);
    return kExitRuntimeError;
  }
  spdlog::info("monitor [{}] recording.mcap: {} messages, {:.1f} MB", mode, messages,
               static_cast<double>(recorder.bytes_written()) / 1e6);
  return kExitOk;
}

// Writes errors.csv, metrics.json, the comms files and the map PNGs; returns kExitOk or the
// error exit code (each failure logged).
int WriteResults(const MonitorNodeOptions& options, const config::Scenario& scenario,
                 const ErrorTracker& tracker, const CommsLedger& comms,
                 const TrialProgress& progress, double wall_s) {
  TrialFacts facts;
  facts.scenario = scenario.name();
  facts.mode = options.mode;
  facts.seed = scenario.seed();
  facts.duration_s = scenario.duration_s();
  facts.final_step = progress.final_step;
  facts.sim_time_s = progress.sim_time_s;
  facts.wall_s = wall_s;
  facts.last_estimate_step = tracker.last_estimate_step();
  for (const config::Robot& robot : scenario.robot()) {
    facts.anchor[robot.id()] = robot.anchor() == config::Robot::BEACON;
  }
  int exit_code = kExitOk;
  const auto stats = tracker.Stats();
  for (const std::string& error : {WriteErrorLog(options.out_dir, tracker.rows()),
                                   WriteMetrics(options.out_dir, facts, stats),
                                   comms.Write(options.out_dir)}) {
    if (!error.empty()) {
      spdlog::error("{}", error);
      exit_code = kExitRuntimeError;
    }
  }
  for (const auto& [id, map] : progress.latest_maps) {
    if (const std::string error = WriteMapPng(options.out_dir, id, map); !error.empty()) {
      spdlog::error("{}", error);
      exit_code = kExitRuntimeError;
    }
  }
  for (const auto& [id, s] : stats) {
    spdlog::info("monitor [{}] robot {}: peak {:.3f} m, rmse {:.3f} m, final {:.3f} m, {} samples "
                 "scored, {} without truth",
                 options.mode, id, s.peak_m, s.rmse_m, s.final_m, s.samples, s.unscored_samples);
  }
  return exit_code;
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
  const int scan_robot_id = ScanRobotId(options, scenario);
  MonitorIo io(options, scan_robot_id);
  CommsLedger comms;

  // Ready only once the agents' estimate writers are matched: nothing they publish is lost.
  const auto startup_deadline = Clock::now() + Seconds(scenario.timing().startup_timeout_s());
  while (io.estimates.MatchedWriters() < robot_count && Clock::now() < startup_deadline &&
         !StopRequested()) {
    io.waitset.Wait(std::chrono::milliseconds(20));
  }
  dds::PublishStatus(io.status, swarm_msg_ROLE_MONITOR, -1, swarm_msg_STATE_READY, -1, 0.0);

  ErrorTracker tracker(scenario.timing().step_s(), scenario.monitor().sample_rate_hz());
  std::unique_ptr<Recorder> recorder = OpenRecorder(options, scenario, scan_robot_id, tracker);
  TrialProgress progress;
  const auto wall_start = Clock::now();
  int exit_code = kExitOk;
  while (true) {
    if (StopRequested()) {
      exit_code = kExitInterrupted;
      break;
    }
    io.waitset.Wait(std::chrono::milliseconds(100));
    if (TakeSamples(io, tracker, recorder.get(), comms, progress) > 0) {
      progress.last_data = Clock::now();
    }
    if (TrialDone(progress, tracker, robot_count)) break;
  }

  // An agent's last counters come just before its goodbye: take them after the loop too.
  io.comms_stats.TakeEach([&](const swarm_msg_CommsStats& c) { comms.Add(c); });
  if (recorder && CloseRecording(*recorder, options.mode) != kExitOk) {
    exit_code = kExitRuntimeError;
  }
  const auto wall_end = progress.finished_at == Clock::time_point::max() ? Clock::now()
                                                                         : progress.finished_at;
  if (const int written = WriteResults(options, scenario, tracker, comms, progress,
                                       Seconds(wall_end - wall_start).count());
      written != kExitOk) {
    exit_code = written;
  }
  if (progress.final_step < 0 && exit_code == kExitOk) exit_code = kExitRuntimeError;
  dds::PublishStatus(io.status, swarm_msg_ROLE_MONITOR, -1,
                     exit_code == kExitOk ? swarm_msg_STATE_FINISHED : swarm_msg_STATE_FAILED,
                     progress.final_step, progress.sim_time_s);
  io.status.WaitForAcks(std::chrono::seconds(1));
  return exit_code;
}

}  // namespace swarm::monitor
