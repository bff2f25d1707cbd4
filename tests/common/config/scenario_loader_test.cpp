// The scenario loader and each component's Create...Options: shipped files load, defaults are
// valid, and every error names file:line:column and the field's path.
#include "common/config/scenario_loader.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/config/comms_options.h"
#include "common/config/estimator_options.h"
#include "common/config/mapper_options.h"
#include "common/config/sensors_options.h"
#include "common/config/timing_options.h"

namespace swarm::config {
namespace {

// A valid scenario's first three lines; a test's block starts on line 4.
constexpr const char* kHead =
    "name: \"t\"\n"
    "arena_file: \"a.csv\"\n"
    "robot { id: 1 } robot { id: 2 }\n";

// Whether `text` starts with `prefix`, shown whole when not.
::testing::AssertionResult StartsWith(const std::string& text, const std::string& prefix) {
  if (text.rfind(prefix, 0) == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "\"" << text << "\" does not start with \"" << prefix << "\"";
}

std::string ErrorOf(const std::string& body) {
  const ScenarioLoadResult result = ParseScenario(kHead + body, "t.pbtxt");
  EXPECT_FALSE(result.scenario.has_value()) << body;
  return result.error;
}

TEST(ScenarioLoader, ShippedScenariosLoad) {
  for (const char* name : {"paper", "swarm", "swarm-harsh", "swarm-anchorless"}) {
    const ScenarioLoadResult result =
        LoadScenario(std::string(SWARM_SCENARIO_DIR) + "/" + name + ".pbtxt");
    EXPECT_TRUE(result.scenario.has_value()) << name << ": " << result.error;
  }
}

TEST(ScenarioLoader, EveryComponentAcceptsItsDefaults) {
  const FieldLocator at("defaults", nullptr);
  EXPECT_EQ(CreateRobotModelOptions(RobotModel(), at).error, "");
  EXPECT_EQ(CreateSensorsOptions(Sensors(), {}, at).error, "");
  EXPECT_EQ(CreateEstimatorOptions(Estimator(), at).error, "");
  EXPECT_EQ(CreateGreedyCiOptions(GreedyCi(), at).error, "");
  EXPECT_EQ(CreateCentralizedOptions(Centralized(), at).error, "");
  EXPECT_EQ(CreateMapperOptions(Mapper(), at).error, "");
  EXPECT_EQ(CreateTimingOptions(Timing(), at).error, "");
  EXPECT_EQ(CreateMonitorOptions(Monitor(), at).error, "");
  EXPECT_EQ(CreateCommsOptions(Comms(), {}, at).error, "");
  const ScenarioLoadResult result = ParseScenario(kHead, "t.pbtxt");
  ASSERT_TRUE(result.scenario.has_value()) << result.error;
  EXPECT_DOUBLE_EQ(result.scenario->estimator().gate_probability(), 0.99);
  EXPECT_DOUBLE_EQ(result.scenario->greedy_ci().correlation_bound(), 1.0);
  EXPECT_DOUBLE_EQ(result.scenario->centralized().wheel_scale_sigma(), 0.0125);
  EXPECT_DOUBLE_EQ(result.scenario->monitor().sample_rate_hz(), 10.0);
}

TEST(ScenarioLoader, CreateReturnsTheOptionsOrTheError) {
  const FieldLocator at("code", nullptr);
  GreedyCi ci;
  ci.set_correlation_bound(0.25);
  const OptionsOrError<GreedyCi> good = CreateGreedyCiOptions(ci, at);
  ASSERT_TRUE(good.options.has_value());
  EXPECT_DOUBLE_EQ(good.options->correlation_bound(), 0.25);
  ci.set_correlation_bound(-0.5);
  const OptionsOrError<GreedyCi> bad = CreateGreedyCiOptions(ci, at);
  EXPECT_FALSE(bad.options.has_value());
  // Without a parse tree: the file and the field, no line.
  EXPECT_EQ(bad.error, "code: correlation_bound: must be in [0, 1] (got -0.5)");
}

TEST(ScenarioLoader, NestedValueIsReportedAtItsOwnLineAndColumn) {
  EXPECT_EQ(ErrorOf("sensors {\n  lidar { beams: 2 }\n}\n"),
            "t.pbtxt:5:11: sensors.lidar.beams: must be >= 3 (got 2)");
  EXPECT_EQ(ErrorOf("greedy_ci { correlation_bound: 1.5 }\n"),
            "t.pbtxt:4:13: greedy_ci.correlation_bound: must be in [0, 1] (got 1.5)");
  EXPECT_NE(ErrorOf("greedy_ci { correlation_bound: nan }\n")
                .find("t.pbtxt:4:13: greedy_ci.correlation_bound: must be in [0, 1]"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("estimator { gate_probability: 1 }\n"),
            "t.pbtxt:4:13: estimator.gate_probability: must be in (0, 1) (got 1)");
  EXPECT_EQ(ErrorOf("centralized { wheel_scale_sigma: -1 }\n"),
            "t.pbtxt:4:15: centralized.wheel_scale_sigma: must be >= 0 (got -1)");
  EXPECT_EQ(ErrorOf("monitor { sample_rate_hz: 0 }\n"),
            "t.pbtxt:4:11: monitor.sample_rate_hz: must be > 0 (got 0)");
  EXPECT_EQ(ErrorOf("timing { step_s: -0.1 }\n"),
            "t.pbtxt:4:10: timing.step_s: must be > 0 (got -0.1)");
  EXPECT_EQ(ErrorOf("robot_model { wheel_base_m: 0 }\n"),
            "t.pbtxt:4:15: robot_model.wheel_base_m: must be > 0 (got 0)");
}

TEST(ScenarioLoader, CrossFieldErrorsNameTheFieldThatConflicts) {
  EXPECT_EQ(ErrorOf("mapper { max_confidence: 20 }\n"),
            "t.pbtxt:4:1: mapper.occupied_threshold: must be in [1, 20] (got 30)");
  EXPECT_TRUE(StartsWith(ErrorOf("mapper { min_range_m: 4 }\n"),
                         "t.pbtxt:4:1: mapper.max_range_m: must be > min_range_m"));
}

TEST(ScenarioLoader, RobotIdsAreAtLeastOneAndUnique) {
  ScenarioLoadResult result =
      ParseScenario("name: \"t\" arena_file: \"a.csv\"\nrobot { id: 0 }\n", "t.pbtxt");
  EXPECT_EQ(result.error, "t.pbtxt:2:9: robot[0].id: must be >= 1 (got 0)");
  result = ParseScenario("name: \"t\" arena_file: \"a.csv\"\nrobot { id: 3 }\nrobot { id: 3 }\n",
                         "t.pbtxt");
  EXPECT_EQ(result.error, "t.pbtxt:3:9: robot[1].id: duplicate id 3");
  result = ParseScenario("name: \"t\" arena_file: \"a.csv\"\nrobot { id: 1 start { y_m: inf } }\n",
                         "t.pbtxt");
  EXPECT_TRUE(StartsWith(result.error, "t.pbtxt:2:23: robot[0].start.y_m: must be finite"));
}

TEST(ScenarioLoader, RobotReferencesMustNameScenarioRobots) {
  EXPECT_TRUE(
      StartsWith(ErrorOf("comms {\n  partition { start_s: 5 end_s: 9 group_a: [1, 7] }\n}\n"),
                 "t.pbtxt:5:35: comms.partition[0].group_a[1]: unknown robot 7"));
  EXPECT_TRUE(StartsWith(ErrorOf("comms { link { sender: 9 } }\n"),
                         "t.pbtxt:4:16: comms.link[0].sender: unknown robot 9"));
  EXPECT_EQ(ErrorOf("comms { link { receiver: 2 faults { loss: 2 } } }\n"),
            "t.pbtxt:4:37: comms.link[0].faults.loss: must be in [0, 1] (got 2)");
  EXPECT_TRUE(StartsWith(ErrorOf("comms { dropout { robot: 4 start_s: 1 end_s: 2 } }\n"),
                         "t.pbtxt:4:19: comms.dropout[0].robot: unknown robot 4"));
  EXPECT_TRUE(StartsWith(ErrorOf("sensors { peer_fix { robots: 5 } }\n"),
                         "t.pbtxt:4:22: sensors.peer_fix.robots[0]: unknown robot 5"));
  EXPECT_TRUE(StartsWith(ErrorOf("comms { partition { start_s: 1 end_s: 2 group_a: 1 group_b: 2 "
                                 "group_b: 8 } }\n"),
                         "t.pbtxt:4:63: comms.partition[0].group_b[1]: unknown robot 8"));
  // 0 is "any robot" where a link override names one.
  EXPECT_TRUE(
      ParseScenario(std::string(kHead) + "comms { link { sender: 0 receiver: 2 } }\n", "t.pbtxt")
          .scenario.has_value());
}

TEST(ScenarioLoader, FieldsOfAnOlderSchemaSayWhereTheyMoved) {
  EXPECT_NE(ErrorOf("estimator { ci_correlation_bound: 0.5 }\n")
                .find("moved to greedy_ci { correlation_bound }"),
            std::string::npos);
  EXPECT_NE(ErrorOf("timing { sample_rate_hz: 5 }\n").find("moved to monitor { sample_rate_hz }"),
            std::string::npos);
  const std::string error = ErrorOf("  duraton_s: 5\n");
  EXPECT_TRUE(StartsWith(error, "t.pbtxt:4:"));
  EXPECT_EQ(error.find("moved"), std::string::npos) << error;
}

}  // namespace
}  // namespace swarm::config
