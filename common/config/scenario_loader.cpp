#include "common/config/scenario_loader.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "common/config/comms_options.h"
#include "common/config/estimator_options.h"
#include "common/config/field_locator.h"
#include "common/config/mapper_options.h"
#include "common/config/sensors_options.h"
#include "common/config/timing_options.h"

namespace swarm::config {
namespace {

namespace pb = google::protobuf;

// The parser's message for a field a scenario may still use from an older schema, with where
// the field lives now; "" for any other message.
std::string MovedFieldHint(const std::string& message) {
  struct Moved {
    const char* old_name;
    const char* hint;
  };
  static constexpr std::array<Moved, 3> kMoved = {{
      {"\"ci_one_weight_per_step\"", "moved to greedy_ci { one_weight_per_step }"},
      {"\"ci_correlation_bound\"", "moved to greedy_ci { correlation_bound }"},
      {"\"sample_rate_hz\"", "moved to monitor { sample_rate_hz }"},
  }};
  for (const Moved& moved : kMoved) {
    if (message.find(moved.old_name) != std::string::npos)
      return std::string(" (") + moved.hint + ")";
  }
  return "";
}

// Keeps the first parse error with its position (protobuf reports lines from 0).
class FirstErrorCollector : public pb::io::ErrorCollector {
 public:
  explicit FirstErrorCollector(std::string name) : name_(std::move(name)) {}
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (!error_.empty()) return;
    error_ = name_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " +
             message + MovedFieldHint(message);
  }
  const std::string& error() const { return error_; }

 private:
  std::string name_;
  std::string error_;
};

// Returns "" or the first error of the scenario's own fields (name, arena, robots, modes), each
// at its field.
std::string CheckRunFields(const Scenario& s, const FieldLocator& at, std::set<int>* ids) {
  FieldChecks check(at, s);
  check.Require(s.has_name() && !s.name().empty(), "name", "missing (give the scenario a name)");
  check.Require(s.has_arena_file(), "arena_file", "missing (e.g. arena_file: \"paper_arena.csv\")");
  check.Positive("duration_s", s.duration_s());
  check.Require(s.robot_size() > 0, "robot", "at least one robot is needed");
  if (check.failed()) return check.error();
  for (int i = 0; i < s.robot_size(); ++i) {
    const Robot& robot = s.robot(i);
    const FieldLocator robot_at = at.Nested(s, "robot", i);
    FieldChecks robot_check(robot_at, robot);
    robot_check.Require(robot.id() >= 1, "id",
                        "must be >= 1 (got " + std::to_string(robot.id()) + ")");
    robot_check.Require(robot.id() < 1 || ids->insert(robot.id()).second, "id",
                        "duplicate id " + std::to_string(robot.id()));
    if (robot_check.failed()) return robot_check.error();
    const Pose& p = robot.start();
    const FieldLocator start_at = robot_at.Nested(robot, "start");
    FieldChecks pose_check(start_at, p);
    pose_check.Finite("x_m", p.x_m());
    pose_check.Finite("y_m", p.y_m());
    pose_check.Finite("theta_rad", p.theta_rad());
    if (pose_check.failed()) return pose_check.error();
  }
  for (int i = 0; i < s.mode_size(); ++i) {
    check.Require(ParseMode(s.mode(i)).has_value(), "mode",
                  "unknown mode \"" + s.mode(i) + "\" (known: " + KnownModeNames() + ")", i);
  }
  return check.error();
}

// Returns "" or the first error of the scenario: its own fields, then each component's block
// through that component's Create...Options.
std::string Validate(const Scenario& s, const FieldLocator& at) {
  std::set<int> ids;
  if (std::string error = CheckRunFields(s, at, &ids); !error.empty()) return error;
  for (const std::string& error : {
           CreateRobotModelOptions(s.robot_model(), at.Nested(s, "robot_model")).error,
           CreateSensorsOptions(s.sensors(), ids, at.Nested(s, "sensors")).error,
           CreateEstimatorOptions(s.estimator(), at.Nested(s, "estimator")).error,
           CreateGreedyCiOptions(s.greedy_ci(), at.Nested(s, "greedy_ci")).error,
           CreateCentralizedOptions(s.centralized(), at.Nested(s, "centralized")).error,
           CreateMapperOptions(s.mapper(), at.Nested(s, "mapper")).error,
           CreateTimingOptions(s.timing(), at.Nested(s, "timing")).error,
           CreateMonitorOptions(s.monitor(), at.Nested(s, "monitor")).error,
           CreateCommsOptions(s.comms(), ids, at.Nested(s, "comms")).error,
       }) {
    if (!error.empty()) return error;
  }
  return "";
}

}  // namespace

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
  const std::string error = Validate(scenario, FieldLocator(name, &tree));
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
