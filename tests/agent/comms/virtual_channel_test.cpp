#include "agent/comms/virtual_channel.h"

#include <gtest/gtest.h>

#include <cmath>

namespace swarm::agent::comms {
namespace {

constexpr double kStep = 0.032;

CommsOptions WithFaults(LinkFaults faults) {
  CommsOptions options;
  options.faults = faults;
  options.seed = 7;
  return options;
}

TEST(VirtualChannel, ACleanLinkDeliversEverythingAtOnce) {
  VirtualChannel channel(1, {});
  for (int i = 0; i < 100; ++i) {
    const Verdict verdict = channel.Admit(2, MessageKind::kEstimate, i * kStep);
    ASSERT_TRUE(verdict.delivered);
    EXPECT_DOUBLE_EQ(verdict.release_s, i * kStep);
  }
  EXPECT_EQ(channel.links().at(2).sent, 100);
  EXPECT_EQ(channel.links().at(2).dropped, 0);
  EXPECT_EQ(channel.links().at(2).delayed, 0);
}

TEST(VirtualChannel, IndependentLossHitsItsRate) {
  VirtualChannel channel(1, WithFaults({.loss = 0.3}));
  constexpr int kMessages = 20000;
  for (int i = 0; i < kMessages; ++i) channel.Admit(2, MessageKind::kEstimate, i * kStep);
  const double rate = static_cast<double>(channel.links().at(2).dropped) / kMessages;
  EXPECT_NEAR(rate, 0.3, 0.015);  // about 4.6 binomial standard deviations
}

TEST(VirtualChannel, BurstLossKeepsItsRateAndBurstLength) {
  VirtualChannel channel(1, WithFaults({.loss = 0.25, .burst_length = 8.0}));
  constexpr int kMessages = 50000;
  int lost = 0, bursts = 0;
  bool previous_lost = false;
  for (int i = 0; i < kMessages; ++i) {
    const bool now_lost = !channel.Admit(2, MessageKind::kEstimate, i * kStep).delivered;
    lost += now_lost;
    if (now_lost && !previous_lost) ++bursts;
    previous_lost = now_lost;
  }
  EXPECT_NEAR(static_cast<double>(lost) / kMessages, 0.25, 0.03);
  EXPECT_NEAR(static_cast<double>(lost) / bursts, 8.0, 1.0);
}

TEST(VirtualChannel, TotalLossDropsEverything) {
  VirtualChannel channel(1, WithFaults({.loss = 1.0}));
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(channel.Admit(3, MessageKind::kDetection, i * kStep).delivered);
  EXPECT_EQ(channel.Totals().dropped, 50);
}

TEST(VirtualChannel, LatencyWithJitterStaysInItsBoundsAndReorders) {
  VirtualChannel channel(1, WithFaults({.latency_s = 0.1, .jitter_s = 0.05}));
  double previous_release = -1.0;
  int reordered = 0;
  for (int i = 0; i < 1000; ++i) {
    const double stamp = i * 0.01;
    const Verdict verdict = channel.Admit(2, MessageKind::kEstimate, stamp);
    ASSERT_TRUE(verdict.delivered);
    EXPECT_GE(verdict.release_s - stamp, 0.05 - 1e-12);
    EXPECT_LE(verdict.release_s - stamp, 0.15 + 1e-12);
    reordered += verdict.release_s < previous_release;
    previous_release = verdict.release_s;
  }
  EXPECT_GT(reordered, 100);  // 10 ms apart with +-50 ms jitter: often overtaken
  EXPECT_EQ(channel.links().at(2).delayed, 1000);
}

TEST(VirtualChannel, RateCapDropsTheExcess) {
  VirtualChannel channel(1, WithFaults({.max_messages_per_s = 10.0}));
  int delivered = 0;
  for (int i = 0; i < 3125; ++i) {  // 100 s at 31.25 Hz
    delivered += channel.Admit(2, MessageKind::kEstimate, i * kStep).delivered;
  }
  EXPECT_NEAR(delivered, 10 * 100 + 10, 15);  // a second's burst, then the refill rate
}

TEST(VirtualChannel, PartitionsAndDropoutsCutOnlyTheirLinksInTheirWindows) {
  CommsOptions options;
  options.partitions.push_back({10.0, 20.0, {1, 2}, {}});
  options.dropouts.push_back({4, 30.0, 40.0});
  VirtualChannel at_1(1, options), at_3(3, options);
  EXPECT_TRUE(at_1.Admit(2, MessageKind::kEstimate, 15.0).delivered);   // same side
  EXPECT_FALSE(at_1.Admit(3, MessageKind::kEstimate, 15.0).delivered);  // across
  EXPECT_FALSE(at_3.Admit(2, MessageKind::kEstimate, 15.0).delivered);  // both ways
  EXPECT_TRUE(at_1.Admit(3, MessageKind::kEstimate, 20.0).delivered);   // healed
  EXPECT_FALSE(at_1.Admit(4, MessageKind::kEstimate, 35.0).delivered);
  EXPECT_TRUE(at_1.Admit(4, MessageKind::kEstimate, 40.0).delivered);
}

TEST(VirtualChannel, LinkOverridesReplaceTheGlobalFaults) {
  CommsOptions options = WithFaults({.loss = 1.0});
  options.overrides.push_back({2, 0, LinkFaults{}});
  VirtualChannel channel(1, options);
  EXPECT_TRUE(channel.Admit(2, MessageKind::kEstimate, 0.0).delivered);
  EXPECT_FALSE(channel.Admit(3, MessageKind::kEstimate, 0.0).delivered);
}

TEST(VirtualChannel, TheSameSeedGivesTheSameFatesWhateverTheTopicInterleaving) {
  const CommsOptions options = WithFaults({.loss = 0.5, .burst_length = 3.0, .latency_s = 0.1,
                                           .jitter_s = 0.05});
  VirtualChannel a(1, options), b(1, options);
  for (int i = 0; i < 200; ++i) {  // b sees the detections before the estimates
    a.Admit(2, MessageKind::kEstimate, i * kStep);
    a.Admit(2, MessageKind::kDetection, i * kStep);
  }
  std::vector<Verdict> b_estimates;
  for (int i = 0; i < 200; ++i) b.Admit(2, MessageKind::kDetection, i * kStep);
  VirtualChannel c(1, options);
  for (int i = 0; i < 200; ++i) {
    const Verdict from_c = c.Admit(2, MessageKind::kEstimate, i * kStep);
    const Verdict from_b = b.Admit(2, MessageKind::kEstimate, i * kStep);
    EXPECT_EQ(from_c.delivered, from_b.delivered);
    EXPECT_DOUBLE_EQ(from_c.release_s, from_b.release_s);
  }
  EXPECT_EQ(a.Totals().dropped, b.Totals().dropped);
}

}  // namespace
}  // namespace swarm::agent::comms
