#include "world/arena_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/config/scenario_loader.h"

namespace swarm::world {
namespace {

namespace fs = std::filesystem;

// A scratch folder per test, removed afterwards.
class ArenaFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("arena_file_test_" + std::string(::testing::UnitTest::GetInstance()
                                                 ->current_test_info()
                                                 ->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  fs::path dir_;
};

config::Scenario WithArena(const std::string& arena_file) {
  config::Scenario scenario;
  scenario.set_arena_file(arena_file);
  return scenario;
}

TEST_F(ArenaFileTest, ReadsTheFileThroughTheCoreParser) {
  const std::string path = Write("a.csv", "bounds,4\nwall,0,0,1,0\nstart,1,1,0\n");
  const ArenaParseResult result = LoadArenaFile(path);
  ASSERT_TRUE(result.arena.has_value()) << result.error;
  EXPECT_DOUBLE_EQ(result.arena->half_extent_m, 4.0);
  EXPECT_EQ(result.arena->walls.size(), 1u);
}

TEST_F(ArenaFileTest, MissingFileNamesThePath) {
  const ArenaParseResult result = LoadArenaFile("/nonexistent/arena.csv");
  EXPECT_FALSE(result.arena.has_value());
  EXPECT_EQ(result.error.rfind("/nonexistent/arena.csv: cannot open arena file", 0), 0u)
      << result.error;
}

TEST_F(ArenaFileTest, BadRowNamesArenaLineAndTheScenarioLineThatNamesIt) {
  const std::string arena = Write("a.csv", "wall,0,0,1,0\nwal,1,2,3,4\n");
  const std::string scenario =
      Write("s.pbtxt", "name: \"t\"\n# arena_file: \"not this line\"\n  arena_file : \"a.csv\"\n");
  const ArenaParseResult result = LoadScenarioArena(WithArena("a.csv"), scenario);
  EXPECT_FALSE(result.arena.has_value());
  EXPECT_EQ(result.error.rfind(arena + ":2: unknown row kind 'wal'", 0), 0u) << result.error;
  EXPECT_NE(result.error.find("; arena_file is set at " + scenario + ":3 "), std::string::npos)
      << result.error;
}

TEST_F(ArenaFileTest, RelativePathStartsAtTheScenarioFolder) {
  Write("a.csv", "bounds,3\n");
  const std::string scenario = Write("s.pbtxt", "arena_file: \"a.csv\"\n");
  const ArenaParseResult found = LoadScenarioArena(WithArena("a.csv"), scenario);
  ASSERT_TRUE(found.arena.has_value()) << found.error;
  EXPECT_DOUBLE_EQ(found.arena->half_extent_m, 3.0);

  const ArenaParseResult missing = LoadScenarioArena(WithArena("b.csv"), scenario);
  EXPECT_EQ(missing.error.rfind((dir_ / "b.csv").string() + ": cannot open arena file", 0), 0u)
      << missing.error;
  EXPECT_NE(missing.error.find(scenario + ":1 "), std::string::npos) << missing.error;
}

TEST_F(ArenaFileTest, ScenarioWithoutTheFieldLineStillNamesTheScenario) {
  const std::string scenario = Write("s.pbtxt", "name: \"t\"\n");
  const ArenaParseResult result = LoadScenarioArena(WithArena("b.csv"), scenario);
  EXPECT_NE(result.error.find("; arena_file is set at " + scenario + " ("), std::string::npos)
      << result.error;
}

}  // namespace
}  // namespace swarm::world
