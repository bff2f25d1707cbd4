// The real swarm over DDS: 6 agent processes (one a beacon) sense each other and fuse greedily.
// 240 s: with the wheel scales estimated, imu-only is good for a minute or two, and fewer robots
// or less time leave too few meetings for peers to matter.
#include <gtest/gtest.h>

#include <fstream>

#include "tests/integration/swarm_run.h"

namespace swarm {
namespace {

class SwarmTrial : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_ = new testing::SwarmRun(
        testing::RunSwarm("--scenario swarm --duration 240 --seed 3 --quiet --mode all",
                          400, "swarm-swarm-trial"));
  }
  static double Mean(const std::string& mode, const std::string& field) {
    return testing::MeanOverRobots(run_->summary, mode, field, /*skip_anchors=*/true);
  }
  static inline testing::SwarmRun* run_ = nullptr;
};

TEST_F(SwarmTrial, EveryModeRanWithSixRobots) {
  ASSERT_EQ(run_->exit_code, 0) << run_->output;
  for (const char* mode : {"odometry", "imu", "greedy-naive", "greedy-ci", "centralized"}) {
    ASSERT_TRUE(run_->summary["modes"].contains(mode)) << mode;
    EXPECT_EQ(run_->summary["modes"][mode]["robots"].size(), 6u) << mode;
    EXPECT_TRUE(run_->summary["modes"][mode]["nees_band"].is_array()) << mode;
  }
  EXPECT_TRUE(run_->summary["modes"]["imu"]["robots"]["1"]["anchor"].get<bool>());
  EXPECT_GT(run_->summary["modes"]["greedy-ci"]["fused"].get<int>(),
            run_->summary["modes"]["imu"]["fused"].get<int>());
}

TEST_F(SwarmTrial, GreedyBeatsImuAndCentralizedIsTheCeiling) {
  ASSERT_EQ(run_->exit_code, 0) << run_->output;
  const double imu = Mean("imu", "rmse_m");
  const double ci = Mean("greedy-ci", "rmse_m");
  const double naive = Mean("greedy-naive", "rmse_m");
  const double centralized = Mean("centralized", "rmse_m");
  EXPECT_LT(ci, 0.7 * imu);
  EXPECT_LT(naive, imu);
  // The joint filter has every measurement with its true correlations: at least as good
  // (a few percent of slack for the two filters' different linearisation points).
  EXPECT_LE(centralized, 1.05 * ci);
}

TEST_F(SwarmTrial, CovarianceIntersectionIsNotOverconfidentNaiveIs) {
  ASSERT_EQ(run_->exit_code, 0) << run_->output;
  const auto& modes = run_->summary["modes"];
  const double ci = modes["greedy-ci"]["nees_mean"].get<double>();
  const double naive = modes["greedy-naive"]["nees_mean"].get<double>();
  EXPECT_LT(ci, modes["greedy-ci"]["nees_band"][1].get<double>());
  EXPECT_GT(naive, ci);
}

}  // namespace
}  // namespace swarm
