#include "agent/stall_monitor.h"

#include <gtest/gtest.h>

namespace swarm::agent {
namespace {

StallOptions Options(StallPolicy policy) {
  StallOptions options;
  options.stall_after_s = 0.25;
  options.policy = policy;
  options.max_predict_s = 2.0;
  return options;
}

TEST(StallMonitorTest, SteadyFramesNeverStall) {
  StallMonitor monitor(Options(StallPolicy::kPredict), 0.0);
  for (int k = 1; k <= 100; ++k) {
    const double t = 0.032 * k;
    EXPECT_FALSE(monitor.OnTick(t));
    EXPECT_FALSE(monitor.OnFrame(t));
    EXPECT_EQ(monitor.Basis(t), EstimateBasis::kFiltered);
    EXPECT_EQ(monitor.PredictSpan(t), 0.0);
  }
  EXPECT_EQ(monitor.stalls(), 0);
}

TEST(StallMonitorTest, ReportsStallOnceAndResumeOnceWithDurations) {
  StallMonitor monitor(Options(StallPolicy::kPredict), 0.0);
  EXPECT_FALSE(monitor.OnFrame(0.2));        // within the limit of the start
  EXPECT_FALSE(monitor.OnFrame(0.4));
  EXPECT_FALSE(monitor.OnTick(0.64));         // 0.24 s of silence: not yet
  const auto stalled = monitor.OnTick(0.74);  // 0.34 s
  ASSERT_TRUE(stalled);
  EXPECT_EQ(stalled->kind, StallEvent::Kind::kStalled);
  EXPECT_NEAR(stalled->gap_s, 0.34, 1e-12);
  EXPECT_TRUE(monitor.stalled());
  for (double t = 1.2; t < 2.0; t += 0.032) EXPECT_FALSE(monitor.OnTick(t));  // said once
  const auto resumed = monitor.OnFrame(2.26);
  ASSERT_TRUE(resumed);
  EXPECT_EQ(resumed->kind, StallEvent::Kind::kResumed);
  EXPECT_NEAR(resumed->gap_s, 2.26 - 0.4, 1e-12);
  EXPECT_FALSE(monitor.stalled());
  EXPECT_FALSE(monitor.OnFrame(2.29));
  EXPECT_EQ(monitor.stalls(), 1);
  EXPECT_NEAR(monitor.longest_gap_s(), 2.26 - 0.4, 1e-12);
}

TEST(StallMonitorTest, SilenceFromTheStartIsAStall) {
  StallMonitor monitor(Options(StallPolicy::kHold), 10.0);
  EXPECT_FALSE(monitor.OnTick(10.2));
  ASSERT_TRUE(monitor.OnTick(10.3));
  EXPECT_EQ(monitor.Basis(10.3), EstimateBasis::kHeld);
}

TEST(StallMonitorTest, LateFrameWithoutATickStillCountsAsAStall) {
  StallMonitor monitor(Options(StallPolicy::kPredict), 0.0);
  const auto resumed = monitor.OnFrame(0.9);
  ASSERT_TRUE(resumed);
  EXPECT_EQ(resumed->kind, StallEvent::Kind::kResumed);
  EXPECT_EQ(monitor.stalls(), 1);
}

TEST(StallMonitorTest, PredictPolicyExtrapolatesUpToTheCapThenHolds) {
  StallMonitor monitor(Options(StallPolicy::kPredict), 0.0);
  monitor.OnFrame(1.0);
  ASSERT_TRUE(monitor.OnTick(1.5));
  EXPECT_EQ(monitor.Basis(1.5), EstimateBasis::kDeadReckoned);
  EXPECT_NEAR(monitor.PredictSpan(1.5), 0.5, 1e-12);
  EXPECT_NEAR(monitor.PredictSpan(2.9), 1.9, 1e-12);
  EXPECT_EQ(monitor.Basis(3.5), EstimateBasis::kHeld);
  EXPECT_NEAR(monitor.PredictSpan(3.5), 2.0, 1e-12);  // the cap: the estimate stops moving
}

TEST(StallMonitorTest, HoldPolicyNeverExtrapolates) {
  StallMonitor monitor(Options(StallPolicy::kHold), 0.0);
  monitor.OnFrame(1.0);
  ASSERT_TRUE(monitor.OnTick(1.5));
  EXPECT_EQ(monitor.Basis(1.5), EstimateBasis::kHeld);
  EXPECT_EQ(monitor.PredictSpan(1.5), 0.0);
}

TEST(StallMonitorTest, EveryStallIsCounted) {
  StallMonitor monitor(Options(StallPolicy::kPredict), 0.0);
  double t = 0.0;
  for (int stall = 0; stall < 3; ++stall) {
    t += 0.5;
    ASSERT_TRUE(monitor.OnTick(t));
    t += 0.1;
    ASSERT_TRUE(monitor.OnFrame(t));
  }
  EXPECT_EQ(monitor.stalls(), 3);
}

TEST(StallPolicyTest, ParsesTheTwoNames) {
  EXPECT_EQ(ParseStallPolicy("predict"), StallPolicy::kPredict);
  EXPECT_EQ(ParseStallPolicy("hold"), StallPolicy::kHold);
  EXPECT_EQ(ParseStallPolicy("Hold"), std::nullopt);
  EXPECT_STREQ(StallPolicyName(StallPolicy::kHold), "hold");
}

}  // namespace
}  // namespace swarm::agent
