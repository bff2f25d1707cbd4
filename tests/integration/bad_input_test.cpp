// Bad input gets one clear line naming the file and line, and exit code 2.
#include <gtest/gtest.h>

#include <fstream>

#include "tests/integration/run_command.h"

namespace swarm {
namespace {

std::string WriteFile(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string Swarm() { return std::string(SWARM_BIN_DIR) + "/swarm"; }

TEST(BadInput, UnknownScenarioKeyNamesLineAndColumn) {
  const std::string dir = testing::MakeTempDir("swarm-bad-input");
  const std::string scenario = WriteFile(dir, "bad.pbtxt",
                                         "name: \"bad\"\narena_file: \"" SWARM_SCENARIO_DIR
                                         "/paper_arena.csv\"\n  duraton_s: 5\n");
  const auto result = testing::RunCommand(Swarm() + " run --scenario " + scenario, 30);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find(scenario + ":3:"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("duraton_s"), std::string::npos) << result.output;
}

TEST(BadInput, WrongValueIsReportedWhereItIs) {
  const std::string dir = testing::MakeTempDir("swarm-bad-input");
  const std::string scenario = WriteFile(
      dir, "bad.pbtxt",
      "name: \"bad\"\narena_file: \"" SWARM_SCENARIO_DIR "/paper_arena.csv\"\nmode: \"imu\"\n"
      "robot { id: 1 start { x_m: 0 y_m: 0 } }\nrobot { id: 1 start { x_m: 1 y_m: 0 } }\n");
  const auto result = testing::RunCommand(Swarm() + " run --scenario " + scenario, 30);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find(scenario + ":5:"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("duplicate id 1"), std::string::npos) << result.output;
}

TEST(BadInput, MalformedArenaNamesFileAndLine) {
  const std::string dir = testing::MakeTempDir("swarm-bad-input");
  const std::string arena = WriteFile(dir, "arena.csv", "# walls\nwall,0,0,1\n");
  const std::string scenario =
      WriteFile(dir, "s.pbtxt",
                "name: \"s\"\narena_file: \"arena.csv\"\nmode: \"imu\"\n"
                "robot { id: 1 start { x_m: 3 y_m: 3 } }\n");
  const auto result = testing::RunCommand(Swarm() + " run --scenario " + scenario, 30);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find(arena + ":2:"), std::string::npos) << result.output;
  // One line, not a cascade.
  EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
}

TEST(BadInput, ImpossibleCommsAreRefusedWithTheirPlace) {
  const std::string dir = testing::MakeTempDir("swarm-bad-input");
  const std::string scenario = WriteFile(
      dir, "bad.pbtxt",
      "name: \"bad\"\narena_file: \"" SWARM_SCENARIO_DIR "/paper_arena.csv\"\nmode: \"imu\"\n"
      "robot { id: 1 start { x_m: 0 y_m: 0 } }\n"
      "comms { partition { start_s: 5 end_s: 9 group_a: 7 } }\n");
  auto result = testing::RunCommand(Swarm() + " run --scenario " + scenario, 30);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find(scenario + ":5:"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("comms.partition[0].group_a[0]: unknown robot 7"), std::string::npos) << result.output;
  result = testing::RunCommand(Swarm() + " run --scenario swarm --loss 1.5", 30);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("--loss must be in [0, 1]"), std::string::npos) << result.output;
  result = testing::RunCommand(Swarm() + " run --scenario swarm --late-policy later", 30);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("--late-policy 'later' unknown"), std::string::npos) << result.output;
}

TEST(BadInput, CorrelationBoundOutsideZeroOneNamesTheField) {
  const std::string dir = testing::MakeTempDir("swarm-bad-input");
  for (const std::string value : {"1.5", "nan"}) {
    const std::string scenario = WriteFile(
        dir, "bad.pbtxt",
        "name: \"bad\"\narena_file: \"" SWARM_SCENARIO_DIR "/paper_arena.csv\"\nmode: \"imu\"\n"
        "robot { id: 1 start { x_m: 0 y_m: 0 } }\n"
        "greedy_ci { correlation_bound: " + value + " }\n");
    const auto result = testing::RunCommand(Swarm() + " run --scenario " + scenario, 30);
    EXPECT_EQ(result.exit_code, 2) << value << ": " << result.output;
    EXPECT_NE(result.output.find(scenario + ":5:"), std::string::npos) << result.output;
    EXPECT_NE(result.output.find("greedy_ci.correlation_bound: must be in [0, 1]"), std::string::npos)
        << result.output;
  }
}

TEST(BadInput, UnknownFlagAndMode) {
  auto result = testing::RunCommand(Swarm() + " run --no-such-flag", 30);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("--no-such-flag"), std::string::npos);
  result = testing::RunCommand(Swarm() + " run --mode telepathy", 30);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("telepathy"), std::string::npos);
  result = testing::RunCommand(Swarm() + " run --scenario no_such_scenario", 30);
  EXPECT_EQ(result.exit_code, 2) << result.output;
}

TEST(BadInput, ProcessesRejectBadFlagsWithExitTwo) {
  for (const char* binary : {"/world", "/agent", "/monitor"}) {
    const auto result =
        testing::RunCommand(std::string(SWARM_BIN_DIR) + binary + " --bogus 1", 10);
    EXPECT_EQ(result.exit_code, 2) << binary << ": " << result.output;
  }
  const auto result = testing::RunCommand(std::string(SWARM_BIN_DIR) + "/agent --id 1 --mode x --scenario y", 10);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  // A mode, but the centralized reference's, not an agent's.
  const auto centralized = testing::RunCommand(
      std::string(SWARM_BIN_DIR) + "/agent --id 1 --mode centralized --scenario y", 10);
  EXPECT_EQ(centralized.exit_code, 2) << centralized.output;
  EXPECT_NE(centralized.output.find("not an agent mode"), std::string::npos) << centralized.output;
}

}  // namespace
}  // namespace swarm
