// Harsh comms between real agent processes: lost, late and very late peer messages.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/integration/swarm_run.h"

namespace swarm {
namespace {

// Six robots for 240 s: fewer, or less time, and imu-only (wheel scales estimated) is as good.
constexpr const char* kBase = "--scenario swarm --duration 240 --seed 3 --quiet --no-record";

double MeanRmse(const testing::SwarmRun& run, const std::string& mode) {
  return testing::MeanOverRobots(run.summary, mode, "rmse_m", /*skip_anchors=*/true);
}

testing::SwarmRun RunComms(const std::string& args) {
  return testing::RunSwarm(std::string(kBase) + " " + args, 300, "swarm-comms-trial");
}

TEST(CommsTrial, TotalLossLeavesGreedyAsImuOnlyAndCountsEveryDrop) {
  const auto imu = RunComms("--mode imu");
  const auto cut = RunComms("--mode greedy-ci --loss 1.0");
  ASSERT_EQ(imu.exit_code, 0) << imu.output;
  ASSERT_EQ(cut.exit_code, 0) << cut.output;
  const auto& comms = cut.summary["modes"]["greedy-ci"]["comms"];
  EXPECT_GT(comms["sent"].get<int64_t>(), 1000);
  EXPECT_EQ(comms["dropped"].get<int64_t>(), comms["sent"].get<int64_t>());
  EXPECT_EQ(cut.summary["modes"]["greedy-ci"]["fused"].get<int64_t>(),
            imu.summary["modes"]["imu"]["fused"].get<int64_t>());  // the IMU's updates only
  const double rmse = MeanRmse(cut, "greedy-ci");
  ASSERT_TRUE(std::isfinite(rmse));
  EXPECT_NEAR(rmse, MeanRmse(imu, "imu"), 0.02 * MeanRmse(imu, "imu"));
}

TEST(CommsTrial, HalfLossWithLatencyStaysCloseToLossless) {
  const auto clean = RunComms("--mode greedy-ci");
  const auto harsh = RunComms("--mode greedy-ci --loss 0.5 --latency-ms 200 --jitter-ms 50");
  ASSERT_EQ(clean.exit_code, 0) << clean.output;
  ASSERT_EQ(harsh.exit_code, 0) << harsh.output;
  const auto& comms = harsh.summary["modes"]["greedy-ci"]["comms"];
  EXPECT_NEAR(comms["dropped"].get<double>() / comms["sent"].get<double>(), 0.5, 0.05);
  EXPECT_GT(comms["late_fused"].get<int64_t>(), 0);
  EXPECT_LE(MeanRmse(harsh, "greedy-ci"), 1.5 * MeanRmse(clean, "greedy-ci"));
}

TEST(CommsTrial, ReplayBeatsFusingLateAsCurrentAndDroppingLate) {
  const std::string late = "--mode greedy-ci --latency-ms 500 --late-policy ";
  const auto replay = RunComms(late + "replay");
  const auto as_current = RunComms(late + "as-current");
  const auto drop = RunComms(late + "drop");
  for (const auto* run : {&replay, &as_current, &drop}) ASSERT_EQ(run->exit_code, 0) << run->output;
  EXPECT_GT(replay.summary["modes"]["greedy-ci"]["comms"]["replays"].get<int64_t>(), 0);
  EXPECT_GT(drop.summary["modes"]["greedy-ci"]["comms"]["too_old"].get<int64_t>(), 0);
  const double replayed = MeanRmse(replay, "greedy-ci");
  EXPECT_LT(replayed, MeanRmse(as_current, "greedy-ci"));
  EXPECT_LT(replayed, MeanRmse(drop, "greedy-ci"));
}

}  // namespace
}  // namespace swarm
