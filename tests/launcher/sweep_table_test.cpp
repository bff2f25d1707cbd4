#include "launcher/sweep_table.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace swarm::launcher {
namespace {

SweepResult Grid(double loss, double latency_ms, double rmse, bool ok = true) {
  SweepResult r;
  r.cell = {"grid-" + std::to_string(loss) + "-" + std::to_string(latency_ms), Mode::kGreedyCi, loss,
            latency_ms, 1.0, "replay", "grid"};
  r.ok = ok;
  r.mean_rmse_m = rmse;
  return r;
}

TEST(SweepTable, DefaultCellsCoverTheGridBurstsPoliciesAndBaselines) {
  const auto cells = DefaultSweepCells(Mode::kGreedyCi);
  int grid = 0, burst = 0, policy = 0, baseline = 0;
  for (const SweepCell& cell : cells) {
    grid += cell.row == "grid";
    burst += cell.row == "burst" && cell.burst_length > 1.0;
    policy += cell.row == "late-policy";
    baseline += cell.row == "baseline";
  }
  EXPECT_EQ(grid, 24);  // 6 losses x 4 latencies
  EXPECT_GT(burst, 0);
  EXPECT_EQ(policy, 2);
  EXPECT_EQ(baseline, 2);
}

TEST(SweepTable, MarkdownPutsLatencyInRowsAndLossInColumns) {
  const std::vector<SweepResult> results = {Grid(0.0, 0, 0.05), Grid(0.5, 0, 0.06),
                                            Grid(0.0, 100, 0.051), Grid(0.5, 100, 0.0, false)};
  const std::string md = FormatSweepMarkdown(results);
  EXPECT_NE(md.find("| latency \\ loss | 0 % | 50 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0 ms | 0.050 | 0.060 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 100 ms | 0.051 | failed |"), std::string::npos) << md;
}

TEST(SweepTable, WritesCsvMarkdownAndPlot) {
  const std::string dir = std::filesystem::temp_directory_path() / "swarm-sweep-table-test";
  std::filesystem::create_directories(dir);
  SweepResult imu;
  imu.cell = {"baseline-imu", Mode::kImu, 0, 0, 1, "replay", "baseline"};
  imu.ok = true;
  imu.mean_rmse_m = 0.1;
  ASSERT_EQ(WriteSweepOutputs(dir, {Grid(0.0, 0, 0.05), Grid(1.0, 0, 0.1), imu}), "");
  std::ifstream csv(dir + "/sweep.csv");
  std::stringstream text;
  text << csv.rdbuf();
  EXPECT_NE(text.str().find("baseline-imu,baseline,imu,"), std::string::npos) << text.str();
  std::ifstream svg(dir + "/sweep.svg");
  std::stringstream plot;
  plot << svg.rdbuf();
  EXPECT_NE(plot.str().find("<polyline"), std::string::npos);
  EXPECT_NE(plot.str().find(">imu</text>"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir + "/sweep.md"));
}

TEST(SweepTable, AnUnwritableFolderIsAnErrorLine) {
  EXPECT_NE(WriteSweepOutputs("/nonexistent/dir", {Grid(0.0, 0, 0.05)}), "");
}

}  // namespace
}  // namespace swarm::launcher
