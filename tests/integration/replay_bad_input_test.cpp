// A replay's bad input: a missing or wrong dataset folder and a malformed dataset line each
// give one line (file:line for the line) and exit code 2, before any process starts; the
// replay process alone says the same.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/integration/run_command.h"

namespace swarm {
namespace {

namespace fs = std::filesystem;

std::string Swarm() { return std::string(SWARM_BIN_DIR) + "/swarm run --scenario mrclam"; }

// A copy of the excerpt with line `line` (1-based) of `file` replaced by `text`.
std::string CorruptedExcerpt(const std::string& file, int line, const std::string& text) {
  const std::string dir = testing::MakeTempDir("swarm-replay-bad") + "/dataset";
  fs::copy(SWARM_EXCERPT_DIR, dir, fs::copy_options::recursive);
  std::ifstream in(dir + "/" + file);
  std::stringstream out;
  std::string current;
  for (int n = 1; std::getline(in, current); ++n) out << (n == line ? text : current) << "\n";
  in.close();
  std::ofstream(dir + "/" + file) << out.str();
  return dir;
}

TEST(ReplayBadInput, NoDatasetSaysHowToGiveIt) {
  const auto result = testing::RunCommand(Swarm(), 60);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("--dataset"), std::string::npos) << result.output;
}

TEST(ReplayBadInput, AMissingFolderIsNamed) {
  const auto result = testing::RunCommand(Swarm() + " --dataset /nonexistent/MRCLAM_Dataset6", 60);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("/nonexistent/MRCLAM_Dataset6"), std::string::npos) << result.output;
  EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
}

TEST(ReplayBadInput, AMalformedLineNamesFileAndLine) {
  const std::string dir = CorruptedExcerpt("Robot2_Measurement.dat", 7, "1248444190.663 \t 14 \t abc \t 0.1");
  const auto result = testing::RunCommand(Swarm() + " --dataset " + dir, 60);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("Robot2_Measurement.dat:7:"), std::string::npos) << result.output;
  EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
}

TEST(ReplayBadInput, TheReplayProcessRefusesItToo) {
  const std::string dir = CorruptedExcerpt("Robot1_Odometry.dat", 9, "1248444187.3 \t 0.1");
  const std::string scenario = testing::MakeTempDir("swarm-replay-bad") + "/s.pbtxt";
  std::ofstream(scenario) << "name: \"s\"\narena_file: \"" SWARM_SCENARIO_DIR
                             "/mrclam_arena.csv\"\nmode: \"landmarks\"\nrobot { id: 1 }\n"
                             "replay { dataset_path: \"" << dir << "\" }\n";
  const auto result = testing::RunCommand(std::string(SWARM_BIN_DIR) + "/replay --scenario " +
                                              scenario + " --run-id replay-bad-input", 60);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("Robot1_Odometry.dat:9:"), std::string::npos) << result.output;
}

}  // namespace
}  // namespace swarm
