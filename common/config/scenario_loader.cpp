#include "common/config/scenario_loader.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace swarm::config {
namespace {

namespace pb = google::protobuf;

constexpr std::array<const char*, 7> kModes = {"odometry",     "imu",       "landmarks", "greedy",
                                             "greedy-naive", "greedy-ci", "centralized"};

// Keeps the first parse error with its position (protobuf reports lines from 0).
class FirstErrorCollector : public pb::io::ErrorCollector {
 public:
  explicit FirstErrorCollector(std::string name) : name_(std::move(name)) {}
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (!error_.empty()) return;
    error_ = name_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " +
             message;
  }
  const std::string& error() const { return error_; }

 private:
  std::string name_;
  std::string error_;
};

// Formats a validation error at the location of `field` in `tree` when it was written there.
class Locator {
 public:
  Locator(std::string name, const pb::TextFormat::ParseInfoTree* tree)
      : name_(std::move(name)), tree_(tree) {}

  std::string At(const pb::Message& message, const char* field, int index,
                 const std::string& what) const {
    const pb::FieldDescriptor* descriptor = message.GetDescriptor()->FindFieldByName(field);
    if (tree_ != nullptr && descriptor != nullptr) {
      const auto location = tree_->GetLocation(descriptor, index);
      if (location.line >= 0) {
        return name_ + ":" + std::to_string(location.line + 1) + ":" +
               std::to_string(location.column + 1) + ": " + field + ": " + what;
      }
    }
    return name_ + ": " + field + ": " + what;
  }

 private:
  std::string name_;
  const pb::TextFormat::ParseInfoTree* tree_;
};

bool Positive(double value) { return std::isfinite(value) && value > 0.0; }
bool NonNegative(double value) { return std::isfinite(value) && value >= 0.0; }

// "" or what is wrong with one link's faults.
std::string CheckLinkFaults(const LinkFaults& f) {
  if (!(f.loss() >= 0.0 && f.loss() <= 1.0)) return "loss must be in [0, 1]";
  if (!NonNegative(f.burst_length())) return "burst_length must be >= 0";
  if (!NonNegative(f.latency_ms()) || f.latency_ms() > 60000.0) return "latency_ms must be in [0, 60000]";
  if (!NonNegative(f.jitter_ms()) || f.jitter_ms() > 60000.0) return "jitter_ms must be in [0, 60000]";
  if (!NonNegative(f.max_messages_per_s())) return "max_messages_per_s must be >= 0";
  return "";
}

std::string CheckComms(const Comms& c, const std::set<int>& ids) {
  if (std::string error = CheckLinkFaults(c.faults()); !error.empty()) return "faults: " + error;
  const auto known = [&](int id) { return id == 0 || ids.count(id) > 0; };
  for (int i = 0; i < c.link_size(); ++i) {
    const std::string where = "link[" + std::to_string(i) + "]: ";
    if (!known(c.link(i).sender()) || !known(c.link(i).receiver())) {
      return where + "sender and receiver must be robot ids (or 0 for any)";
    }
    if (std::string error = CheckLinkFaults(c.link(i).faults()); !error.empty()) return where + error;
  }
  for (int i = 0; i < c.partition_size(); ++i) {
    const Partition& p = c.partition(i);
    const std::string where = "partition[" + std::to_string(i) + "]: ";
    if (!NonNegative(p.start_s()) || !(p.end_s() > p.start_s())) return where + "need 0 <= start_s < end_s";
    if (p.group_a_size() == 0) return where + "group_a is empty";
    for (const int id : p.group_a()) if (!ids.count(id)) return where + "unknown robot " + std::to_string(id);
    for (const int id : p.group_b()) if (!ids.count(id)) return where + "unknown robot " + std::to_string(id);
  }
  for (int i = 0; i < c.dropout_size(); ++i) {
    const Dropout& d = c.dropout(i);
    const std::string where = "dropout[" + std::to_string(i) + "]: ";
    if (!ids.count(d.robot())) return where + "unknown robot " + std::to_string(d.robot());
    if (!NonNegative(d.start_s()) || !(d.end_s() > d.start_s())) return where + "need 0 <= start_s < end_s";
  }
  if (!NonNegative(c.history_s()) || c.history_s() > 60.0) return "history_s must be in [0, 60]";
  return "";
}

// Returns "" or the first semantic error. Locations are those of the top-level fields
// (nested fields name their path).
std::string Validate(const Scenario& s, const Locator& at) {
  if (!s.has_name() || s.name().empty()) return at.At(s, "name", -1, "missing (give the scenario a name)");
  if (!s.has_arena_file()) return at.At(s, "arena_file", -1, "missing (e.g. arena_file: \"paper_arena.csv\")");
  if (!Positive(s.duration_s())) return at.At(s, "duration_s", -1, "must be > 0 seconds");
  if (s.robot_size() == 0) return at.At(s, "robot", -1, "at least one robot is needed");
  std::set<int> ids;
  for (int i = 0; i < s.robot_size(); ++i) {
    const Robot& robot = s.robot(i);
    if (robot.id() < 1) return at.At(s, "robot", i, "id must be >= 1");
    if (!ids.insert(robot.id()).second) {
      return at.At(s, "robot", i, "duplicate id " + std::to_string(robot.id()));
    }
    const Pose& p = robot.start();
    if (!std::isfinite(p.x_m()) || !std::isfinite(p.y_m()) || !std::isfinite(p.theta_rad())) {
      return at.At(s, "robot", i, "start pose must be finite");
    }
  }
  for (int i = 0; i < s.mode_size(); ++i) {
    if (!IsKnownMode(s.mode(i))) {
      return at.At(s, "mode", i,
                   "unknown mode \"" + s.mode(i) + "\" (known: " + KnownModesList() + ")");
    }
  }
  const RobotModel& m = s.robot_model();
  if (!Positive(m.wheel_radius_m()) || !Positive(m.wheel_base_m()) || !Positive(m.body_radius_m())) {
    return at.At(s, "robot_model", -1, "wheel_radius_m, wheel_base_m, body_radius_m must be > 0");
  }
  const Sensors& sensors = s.sensors();
  if (!NonNegative(sensors.slip().random_sigma()) || !Positive(sensors.slip().left_scale()) ||
      !Positive(sensors.slip().right_scale())) {
    return at.At(s, "sensors", -1, "slip: random_sigma must be >= 0 and scales > 0");
  }
  if (sensors.lidar().beams() < 3 || !Positive(sensors.lidar().fov_deg()) ||
      sensors.lidar().fov_deg() > 360.0 || !Positive(sensors.lidar().max_range_m()) ||
      !NonNegative(sensors.lidar().range_sigma_m())) {
    return at.At(s, "sensors", -1, "lidar: beams >= 3, 0 < fov_deg <= 360, max_range_m > 0, range_sigma_m >= 0");
  }
  if (!NonNegative(sensors.imu().yaw_sigma_rad())) return at.At(s, "sensors", -1, "imu: yaw_sigma_rad must be >= 0");
  const PeerSensor& peer = sensors.peer_sensor();
  if (!Positive(peer.range_m()) || !Positive(peer.fov_deg()) || peer.fov_deg() > 360.0 ||
      !NonNegative(peer.range_sigma_m()) || !NonNegative(peer.bearing_sigma_rad()) ||
      !(peer.detection_probability() >= 0.0 && peer.detection_probability() <= 1.0)) {
    return at.At(s, "sensors", -1, "peer_sensor: range_m > 0, 0 < fov_deg <= 360, sigmas >= 0, detection_probability in [0, 1]");
  }
  if (!Positive(sensors.peer_fix().period_s()) || !NonNegative(sensors.peer_fix().sigma_m())) {
    return at.At(s, "sensors", -1, "peer_fix: period_s must be > 0 and sigma_m >= 0");
  }
  const Estimator& e = s.estimator();
  if (!Positive(e.initial_sigma_xy_m()) || !Positive(e.initial_sigma_theta_rad()) ||
      !NonNegative(e.slip_sigma()) || !NonNegative(e.scale_sigma()) || !Positive(e.imu_sigma_rad()) ||
      !NonNegative(e.wheel_scale_sigma())) {
    return at.At(s, "estimator", -1, "sigmas must be >= 0 (initial and imu sigmas > 0)");
  }
  if (!Positive(e.beacon_sigma_m())) return at.At(s, "estimator", -1, "beacon_sigma_m must be > 0");
  if (!(e.gate_probability() > 0.0 && e.gate_probability() < 1.0)) {
    return at.At(s, "estimator", -1, "gate_probability must be in (0, 1)");
  }
  if (!(e.ci_correlation_bound() >= 0.0 && e.ci_correlation_bound() <= 1.0)) {
    return at.At(s, "estimator", -1, "ci_correlation_bound must be in [0, 1]");
  }
  const Mapper& g = s.mapper();
  if (g.width_cells() < 1 || g.height_cells() < 1 || g.width_cells() > 10000 ||
      g.height_cells() > 10000 || !Positive(g.resolution_m()) || g.hit_increment() < 0 ||
      g.miss_decrement() < 0 || g.max_confidence() < 1 || g.max_confidence() > 255 ||
      g.beam_stride() < 1 || !Positive(g.publish_period_s())) {
    return at.At(s, "mapper", -1, "grid 1..10000 cells, resolution > 0, max_confidence 1..255, beam_stride >= 1");
  }
  const Timing& t = s.timing();
  if (!Positive(t.step_s()) || !Positive(t.rate()) || !Positive(t.stall_timeout_s()) ||
      !Positive(t.startup_timeout_s()) || !Positive(t.sample_rate_hz())) {
    return at.At(s, "timing", -1, "step_s, rate, timeouts and sample_rate_hz must be > 0");
  }
  if (std::string error = CheckComms(s.comms(), ids); !error.empty()) {
    return at.At(s, "comms", -1, error);
  }
  return "";
}

}  // namespace

bool IsKnownMode(const std::string& mode) {
  for (const char* known : kModes) {
    if (mode == known) return true;
  }
  return false;
}

const char* KnownModesList() {
  return "odometry, imu, landmarks, greedy, greedy-naive, greedy-ci, centralized";
}

ScenarioLoadResult ParseScenario(const std::string& text, const std::string& name) {
  ScenarioLoadResult result;
  Scenario scenario;
  FirstErrorCollector errors(name);
  pb::TextFormat::ParseInfoTree tree;
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&tree);
  if (!parser.ParseFromString(text, &scenario)) {
    result.error = errors.error().empty() ? name + ": cannot parse scenario" : errors.error();
    return result;
  }
  const std::string error = Validate(scenario, Locator(name, &tree));
  if (!error.empty()) {
    result.error = error;
    return result;
  }
  result.scenario = std::move(scenario);
  return result;
}

ScenarioLoadResult LoadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    ScenarioLoadResult result;
    result.error = path + ": cannot open scenario file (a shipped name like 'paper', or a path)";
    return result;
  }
  std::stringstream text;
  text << in.rdbuf();
  ScenarioLoadResult result = ParseScenario(text.str(), path);
  result.directory = std::filesystem::path(path).parent_path().string();
  return result;
}

std::string WriteScenario(const Scenario& scenario, const std::string& path) {
  std::string text;
  if (!pb::TextFormat::PrintToString(scenario, &text)) return path + ": cannot format scenario";
  std::ofstream out(path);
  out << "# Resolved scenario of this run (flags applied); every process of the run read it.\n"
      << text;
  if (!out) return path + ": cannot write scenario";
  return "";
}

std::string ArenaPath(const Scenario& scenario, const std::string& scenario_directory) {
  const std::filesystem::path arena(scenario.arena_file());
  if (arena.is_absolute() || scenario_directory.empty()) return arena.string();
  return (std::filesystem::path(scenario_directory) / arena).string();
}

}  // namespace swarm::config
