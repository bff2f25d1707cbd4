#include "launcher/scenario_resolver.h"

#include <filesystem>
#include <random>

#include "common/config/scenario_loader.h"
#include "replay/scenario_options.h"
#include "world/arena_file.h"
#include "world/core/random_streams.h"
#include "world/core/ray_cast.h"

namespace swarm::launcher {
namespace {

namespace fs = std::filesystem;

// Clearance of a generated start pose from walls and from other robots' starts.
constexpr double kWallClearance_m = 0.6;
constexpr double kRobotClearance_m = 1.2;

bool IsFree(const world::Arena& arena, const Eigen::Vector2d& p, const config::Scenario& s) {
  for (const world::Segment& segment : arena.AllSegments()) {
    if (world::DistanceToSegment(p, segment) < kWallClearance_m) return false;
  }
  for (const config::Robot& robot : s.robot()) {
    if ((Eigen::Vector2d(robot.start().x_m(), robot.start().y_m()) - p).norm() < kRobotClearance_m) {
      return false;
    }
  }
  return true;
}

std::string AddGeneratedRobots(config::Scenario& s, int count, const world::Arena& arena) {
  std::mt19937_64 rng = world::MakeStream(s.seed(), 0, "launcher/start_poses");
  std::uniform_real_distribution<double> coordinate(-arena.half_extent_m, arena.half_extent_m);
  std::uniform_real_distribution<double> heading(-3.14159, 3.14159);
  int next_id = 1;
  for (const config::Robot& robot : s.robot()) next_id = std::max(next_id, robot.id() + 1);
  constexpr int kAttemptsPerRobot = 10000;
  while (s.robot_size() < count) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerRobot && !placed; ++attempt) {
      const Eigen::Vector2d p(coordinate(rng), coordinate(rng));
      if (!IsFree(arena, p, s)) continue;
      config::Robot* robot = s.add_robot();
      robot->set_id(next_id++);
      robot->mutable_start()->set_x_m(p.x());
      robot->mutable_start()->set_y_m(p.y());
      robot->mutable_start()->set_theta_rad(heading(rng));
      placed = true;
    }
    if (!placed) {
      return "--robots " + std::to_string(count) + ": no free start pose left in the arena after " +
             std::to_string(s.robot_size()) + " robots";
    }
  }
  return "";
}

// The global link faults (each flag checked against its range, then applied) and the late
// policy. "" or the first bad flag.
std::string ApplyCommsOverrides(const ScenarioOverrides& overrides, config::Scenario& s) {
  // The global link faults: each flag checked against its range, then applied.
  config::LinkFaults& faults = *s.mutable_comms()->mutable_faults();
  struct FaultFlag {
    const std::optional<double>& value;
    double max;
    const char* what;
    void (config::LinkFaults::*set)(double);
  };
  for (const FaultFlag& flag : {
           FaultFlag{overrides.loss, 1.0, "--loss must be in [0, 1]", &config::LinkFaults::set_loss},
           FaultFlag{overrides.latency_ms, 60000.0, "--latency-ms must be in [0, 60000]",
                     &config::LinkFaults::set_latency_ms},
           FaultFlag{overrides.jitter_ms, 60000.0, "--jitter-ms must be in [0, 60000]",
                     &config::LinkFaults::set_jitter_ms},
           FaultFlag{overrides.burst_length, 1e6, "--burst-length must be in [0, 1e6] messages",
                     &config::LinkFaults::set_burst_length}}) {
    if (!flag.value) continue;
    if (!(*flag.value >= 0.0 && *flag.value <= flag.max)) {
      return flag.what;
    }
    (faults.*flag.set)(*flag.value);
  }
  if (overrides.late_policy) {
    const std::string& policy = *overrides.late_policy;
    config::Comms& comms = *s.mutable_comms();
    if (policy == "replay") {
      comms.set_late_policy(config::Comms::REPLAY);
    } else if (policy == "as-current") {
      comms.set_late_policy(config::Comms::AS_CURRENT);
    } else if (policy == "drop") {
      comms.set_late_policy(config::Comms::DROP_LATE);
    } else {
      return "--late-policy '" + policy + "' unknown (replay, as-current, drop)";
    }
  }
  return "";
}

// --robots: keeps the first N robots, or adds generated ones up to N. "" or an error line.
std::string ApplyRobotCount(const ScenarioOverrides& overrides, const world::Arena& arena,
                            config::Scenario& s) {
  if (overrides.robots) {
    const int count = *overrides.robots;
    if (count < 1 || count > 100) {
      return "--robots must be in 1..100 (got " + std::to_string(count) + ")";
    }
    while (s.robot_size() > count) s.mutable_robot()->RemoveLast();
    return AddGeneratedRobots(s, count, arena);
  }
  return "";
}

// Points a replay at --dataset, applies --robots (a replay keeps only the first N of the
// dataset's robots; a simulation adds free start poses) and fills a replay's robots, landmarks
// and duration from its dataset. Returns "" or the error.
std::string ApplyReplayAndRobots(const ScenarioOverrides& overrides, const world::Arena& arena,
                                 const std::string& scenario_directory, config::Scenario& s) {
  if (overrides.dataset) {
    if (!s.has_replay()) {
      return "--dataset: scenario '" + s.name() + "' replays no dataset (it has no replay block)";
    }
    s.mutable_replay()->set_dataset_path(
        fs::absolute(*overrides.dataset).lexically_normal().string());
  }
  if (s.has_replay() && overrides.robots && *overrides.robots > s.robot_size()) {
    return "--robots " + std::to_string(*overrides.robots) + ": a replay has only the dataset's " +
           std::to_string(s.robot_size()) + " robots";
  }
  if (std::string error = ApplyRobotCount(overrides, arena, s); !error.empty()) return error;
  if (!s.has_replay()) return "";
  replay::ReplayTimeline timeline;
  if (std::string error = replay::LoadReplay(s, scenario_directory, &timeline); !error.empty()) {
    return error;
  }
  replay::FillScenarioFromReplay(timeline, replay::DatasetPath(s, scenario_directory), &s);
  return "";
}

}  // namespace

std::string ShippedScenarioDirectory() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path beside = exe.parent_path() / "../share/greedy-swarm/scenarios";
    if (fs::is_directory(beside)) return fs::canonical(beside).string();
  }
  return SWARM_SOURCE_SCENARIO_DIR;
}

ResolvedScenario ResolveScenario(const std::string& name_or_path, const ScenarioOverrides& overrides) {
  ResolvedScenario result;
  const bool is_name = name_or_path.find('/') == std::string::npos &&
                       name_or_path.find('.') == std::string::npos;
  result.source_path =
      is_name ? ShippedScenarioDirectory() + "/" + name_or_path + ".pbtxt" : name_or_path;
  if (is_name && !fs::exists(result.source_path)) {
    result.error = "scenario '" + name_or_path + "' is not shipped (look in " +
                   ShippedScenarioDirectory() + ", or give a file path)";
    return result;
  }
  config::ScenarioLoadResult loaded = config::LoadScenario(result.source_path);
  if (!loaded.scenario) {
    result.error = loaded.error;
    return result;
  }
  config::Scenario s = std::move(*loaded.scenario);
  const std::string arena_path = config::ArenaPath(s, loaded.directory);
  const world::ArenaParseResult arena = world::LoadScenarioArena(s, result.source_path);
  if (!arena.arena) {
    result.error = arena.error;
    return result;
  }
  s.set_arena_file(fs::absolute(arena_path).lexically_normal().string());

  if (overrides.seed) s.set_seed(*overrides.seed);
  if (overrides.duration_s) {
    if (!(*overrides.duration_s > 0.0)) {
      result.error = "--duration must be > 0 seconds";
      return result;
    }
    s.set_duration_s(*overrides.duration_s);
  }
  if (overrides.mode && *overrides.mode != "all") {
    if (!ParseMode(*overrides.mode)) {
      result.error = "--mode '" + *overrides.mode + "' unknown (known: " + KnownModeNames() +
                     ", or all)";
      return result;
    }
    s.clear_mode();
    s.add_mode(*overrides.mode);
  }
  if (s.mode_size() == 0) {
    result.error = result.source_path + ": mode: the scenario lists no mode (and no --mode given)";
    return result;
  }
  if (overrides.realtime) s.mutable_timing()->set_pacing(config::Timing::REALTIME);
  if (overrides.rate) {
    if (!(*overrides.rate > 0.0)) {
      result.error = "--rate must be > 0";
      return result;
    }
    s.mutable_timing()->set_rate(*overrides.rate);
  }
  if (std::string error = ApplyCommsOverrides(overrides, s); !error.empty()) {
    result.error = error;
    return result;
  }
  if (std::string error = ApplyReplayAndRobots(overrides, *arena.arena, loaded.directory, s);
      !error.empty()) {
    result.error = error;
    return result;
  }
  result.scenario = std::move(s);
  return result;
}

}  // namespace swarm::launcher
