// The MR.CLAM replay over DDS: the replay process publishes the first 120 s of dataset 6
// (tests/data/mrclam6-excerpt, cut from the full files by scripts/make-mrclam-excerpt.sh) in
// place of the world; five agent processes (or the centralized reference) fuse it; the monitor
// scores against the Vicon truth. Every mode of the shipped mrclam scenario, lockstep.
#include <gtest/gtest.h>

#include "tests/integration/swarm_run.h"

namespace swarm {
namespace {

class ReplayTrial : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_ = new testing::SwarmRun(testing::RunSwarm(
        "--scenario mrclam --dataset " SWARM_EXCERPT_DIR " --quiet --no-record --mode all", 600,
        "swarm-replay-trial"));
  }
  static const nlohmann::json& Robots(const std::string& mode) {
    return run_->summary["modes"][mode]["robots"];
  }
  static double Mean(const std::string& mode, const std::string& field) {
    return testing::MeanOverRobots(run_->summary, mode, field, /*skip_anchors=*/false);
  }
  static inline testing::SwarmRun* run_ = nullptr;
};

TEST_F(ReplayTrial, EveryModeRanWithTheDatasetsFiveRobots) {
  ASSERT_EQ(run_->exit_code, 0) << run_->output;
  for (const char* mode : {"odometry", "landmarks", "greedy-naive", "greedy-ci", "centralized"}) {
    ASSERT_TRUE(run_->summary["modes"].contains(mode)) << mode;
    ASSERT_EQ(Robots(mode).size(), 5u) << mode;
    for (const auto& [id, robot] : Robots(mode).items()) {
      // The excerpt has 108 s of odometry (it starts 12 s in), sampled at 10 Hz.
      EXPECT_GT(robot["samples"].get<int>(), 1000) << mode << " robot " << id;
      EXPECT_TRUE(robot["heading_rmse_rad"].is_number()) << mode << " robot " << id;
      EXPECT_TRUE(robot["nees_mean"].is_number()) << mode << " robot " << id;
    }
  }
  // Dead reckoning fuses nothing; the others fuse landmarks, the greedy ones peers too.
  EXPECT_EQ(run_->summary["modes"]["odometry"]["fused"].get<int>(), 0);
  EXPECT_GT(run_->summary["modes"]["landmarks"]["fused"].get<int>(), 100);
  EXPECT_GT(run_->summary["modes"]["greedy-ci"]["fused"].get<int>(),
            run_->summary["modes"]["landmarks"]["fused"].get<int>());
}

TEST_F(ReplayTrial, GreedyCiBeatsOdometryAndLandmarksForTheRobotsThatSeePeers) {
  ASSERT_EQ(run_->exit_code, 0) << run_->output;
  EXPECT_LT(Mean("greedy-ci", "rmse_m"), Mean("odometry", "rmse_m"));
  // A robot sees peers when greedy-ci fused more than its landmarks alone.
  double ci = 0.0, landmarks = 0.0;
  int seeing = 0;
  for (const auto& [id, robot] : Robots("greedy-ci").items()) {
    const auto& alone = Robots("landmarks")[id];
    if (robot["fused"].get<int>() <= alone["fused"].get<int>()) continue;
    ci += robot["rmse_m"].get<double>();
    landmarks += alone["rmse_m"].get<double>();
    ++seeing;
  }
  ASSERT_GE(seeing, 3) << run_->output;
  EXPECT_LT(ci, landmarks) << seeing << " robots see peers";
}

// On the full dataset the joint filter is the better one; on this short excerpt it is not
// (measured: 0.081 m against greedy-ci's 0.073 m, robot 2's first minute, where the joint
// update takes in a bad start the conservative CI discounts), so the bound has slack for it.
TEST_F(ReplayTrial, CentralizedIsCloseToGreedyCi) {
  ASSERT_EQ(run_->exit_code, 0) << run_->output;
  EXPECT_LE(Mean("centralized", "rmse_m"), 1.2 * Mean("greedy-ci", "rmse_m"));
}

}  // namespace
}  // namespace swarm
