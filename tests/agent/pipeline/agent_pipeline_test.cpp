#include "agent/pipeline/agent_pipeline.h"

#include <gtest/gtest.h>

namespace swarm::agent {
namespace {

PipelineOptions Options(
    LatePolicy policy, Mode mode = Mode::kGreedyNaive, double wheel_scale_sigma = 0.0,
    estimation::WheelScaleStates wheel_scale_states = estimation::WheelScaleStates::kConsider) {
  PipelineOptions options;
  options.wheel_scale_sigma = wheel_scale_sigma;
  options.wheel_scale_states = wheel_scale_states;
  options.mode = mode;
  options.late_policy = policy;
  options.history_steps = 10;
  options.grid.width_cells = 8;  // the mapper plays no part here
  options.grid.height_cells = 8;
  return options;
}

// Both wheels turn alike: the robot drives along +x.
StepInput Step(int64_t step) {
  StepInput input;
  input.step = step;
  input.stamp_s = 0.032 * static_cast<double>(step);
  input.odometry = {0.05, 0.05};
  input.imu_yaw_rad = 0.0;
  return input;
}

// A peer at the origin saw us 2 m ahead: it pulls our x toward 2 m at that step.
PeerGroup SeenAt(int64_t step) {
  PeerItem item;
  item.peer_id = 2;
  item.we_are_target = true;
  item.sighting.range_bearing = Eigen::Vector2d(2.0, 0.0);
  item.sighting.sensor_covariance = Eigen::Vector2d(1e-4, 1e-4).asDiagonal();
  item.sighting.other_pose = Pose2(0.0, 0.0, 0.0);
  item.sighting.other_covariance = Eigen::Matrix3d::Identity() * 1e-6;
  return {step, {item}};
}

AgentPipeline Start(
    LatePolicy policy, Mode mode = Mode::kGreedyNaive, double wheel_scale_sigma = 0.0,
    estimation::WheelScaleStates wheel_scale_states = estimation::WheelScaleStates::kConsider) {
  return AgentPipeline(Options(policy, mode, wheel_scale_sigma, wheel_scale_states),
                       Pose2(1.9, 0.1, 0.0), Eigen::Vector3d(0.04, 0.04, 1e-4).asDiagonal());
}

// Runs steps 0..last; `group` arrives with the input of step `arrives_at`.
AgentPipeline RunSteps(
    LatePolicy policy, std::optional<PeerGroup> group, int64_t arrives_at, int64_t last,
    std::vector<LateFate>* fates = nullptr, Mode mode = Mode::kGreedyNaive,
    double wheel_scale_sigma = 0.0,
    estimation::WheelScaleStates wheel_scale_states = estimation::WheelScaleStates::kConsider) {
  AgentPipeline pipeline = Start(policy, mode, wheel_scale_sigma, wheel_scale_states);
  for (int64_t k = 0; k <= last; ++k) {
    StepInput input = Step(k);
    if (group && k == arrives_at) input.peer_groups.push_back(*group);
    const auto late = pipeline.Process(input);
    if (fates) fates->insert(fates->end(), late.begin(), late.end());
  }
  return pipeline;
}

TEST(AgentPipeline, ReplayMakesALateMeasurementWorthAnOnTimeOne) {
  for (const Mode mode : {Mode::kGreedyNaive, Mode::kGreedyCi}) {
    const AgentPipeline on_time = RunSteps(LatePolicy::kReplay, SeenAt(5), 6, 15, nullptr, mode);
    std::vector<LateFate> fates;
    const AgentPipeline late = RunSteps(LatePolicy::kReplay, SeenAt(5), 9, 15, &fates, mode);
    EXPECT_LT((late.pose() - on_time.pose()).norm(), 1e-12);
    EXPECT_LT((late.covariance() - on_time.covariance()).norm(), 1e-15);
    ASSERT_EQ(fates.size(), 1u);
    EXPECT_TRUE(fates[0].fused);
    EXPECT_EQ(late.totals().replays, 1);
    EXPECT_EQ(late.totals().replayed_steps, 3);  // steps 6, 7, 8 re-applied
    EXPECT_EQ(late.totals().peer_fused, 1);      // counted once, not once per replay
  }
}

TEST(AgentPipeline, ReplayIsExactWithWheelScaleConsiderStates) {
  for (const Mode mode : {Mode::kGreedyNaive, Mode::kGreedyCi}) {
    const AgentPipeline on_time =
        RunSteps(LatePolicy::kReplay, SeenAt(5), 6, 15, nullptr, mode, 0.0125);
    const AgentPipeline late = RunSteps(LatePolicy::kReplay, SeenAt(5), 9, 15, nullptr, mode, 0.0125);
    EXPECT_LT((late.pose() - on_time.pose()).norm(), 1e-12);
    EXPECT_LT((late.covariance() - on_time.covariance()).norm(), 1e-15);
    EXPECT_LT((late.augmented_covariance() - on_time.augmented_covariance()).norm(), 1e-15);
    const double cross = late.augmented_covariance().topRightCorner<3, 2>().norm();
    EXPECT_GT(cross, 0.0);
    EXPECT_EQ(late.totals().replays, 1);
  }
}

TEST(AgentPipeline, ReplayIsExactWithEstimatedWheelScaleStates) {
  constexpr auto kEstimate = estimation::WheelScaleStates::kEstimate;
  for (const Mode mode : {Mode::kGreedyNaive, Mode::kGreedyCi}) {
    const AgentPipeline on_time =
        RunSteps(LatePolicy::kReplay, SeenAt(5), 6, 15, nullptr, mode, 0.0125, kEstimate);
    std::vector<LateFate> fates;
    const AgentPipeline late =
        RunSteps(LatePolicy::kReplay, SeenAt(5), 9, 15, &fates, mode, 0.0125, kEstimate);
    ASSERT_EQ(fates.size(), 1u);
    EXPECT_TRUE(fates[0].fused);
    EXPECT_LT((late.pose() - on_time.pose()).norm(), 1e-12);
    EXPECT_LT((late.augmented_covariance() - on_time.augmented_covariance()).norm(), 1e-15);
    EXPECT_LT((late.wheel_scale() - on_time.wheel_scale()).norm(), 1e-15);
    // The peer's pull on x reached the scale estimate (through the pose's cross-covariance),
    // so the replay had something to carry; without the peer it is another estimate.
    EXPECT_GT(late.wheel_scale().norm(), 0.0);
    const AgentPipeline without =
        RunSteps(LatePolicy::kReplay, std::nullopt, 0, 15, nullptr, mode, 0.0125, kEstimate);
    EXPECT_GT((late.wheel_scale() - without.wheel_scale()).norm(), 1e-9);
    EXPECT_EQ(late.totals().replays, 1);
    EXPECT_EQ(late.totals().replayed_steps, 3);
    EXPECT_EQ(late.totals().peer_fused, 1);
  }
}

TEST(AgentPipeline, OnTimeFusionNeedsNoReplay) {
  std::vector<LateFate> fates;
  const AgentPipeline pipeline = RunSteps(LatePolicy::kReplay, SeenAt(5), 6, 10, &fates);
  EXPECT_TRUE(fates.empty());
  EXPECT_EQ(pipeline.totals().replays, 0);
  EXPECT_EQ(pipeline.totals().peer_fused, 1);
}

TEST(AgentPipeline, FusingLateAsCurrentIsNotTheSameAsAtItsStamp) {
  const AgentPipeline on_time = RunSteps(LatePolicy::kReplay, SeenAt(5), 6, 15);
  std::vector<LateFate> fates;
  const AgentPipeline as_current = RunSteps(LatePolicy::kAsCurrent, SeenAt(5), 9, 15, &fates);
  ASSERT_EQ(fates.size(), 1u);
  EXPECT_TRUE(fates[0].fused);
  // The robot moved ~15 mm since the stamp: "now" is pulled back toward where it was then.
  EXPECT_GT((as_current.pose() - on_time.pose()).head<2>().norm(), 1e-3);
}

TEST(AgentPipeline, DroppedAndTooOldMeasurementsLeaveTheFilterAsWithout) {
  const AgentPipeline without = RunSteps(LatePolicy::kReplay, std::nullopt, 0, 30);
  std::vector<LateFate> dropped_fates, old_fates;
  const AgentPipeline dropped = RunSteps(LatePolicy::kDrop, SeenAt(5), 9, 30, &dropped_fates);
  const AgentPipeline too_old = RunSteps(LatePolicy::kReplay, SeenAt(5), 25, 30, &old_fates);
  for (const AgentPipeline* p : {&dropped, &too_old}) {
    EXPECT_LT((p->pose() - without.pose()).norm(), 1e-12);
    EXPECT_EQ(p->totals().peer_fused, 0);
  }
  ASSERT_EQ(dropped_fates.size(), 1u);
  EXPECT_FALSE(dropped_fates[0].fused);
  ASSERT_EQ(old_fates.size(), 1u);  // 20 steps late, 10 kept
  EXPECT_FALSE(old_fates[0].fused);
}

TEST(AgentPipeline, PeerMeasurementsAreIgnoredOutsideGreedyModes) {
  const AgentPipeline without = RunSteps(LatePolicy::kReplay, std::nullopt, 0, 10, nullptr, Mode::kImu);
  const AgentPipeline with = RunSteps(LatePolicy::kReplay, SeenAt(5), 6, 10, nullptr, Mode::kImu);
  EXPECT_LT((with.pose() - without.pose()).norm(), 1e-15);
}

}  // namespace
}  // namespace swarm::agent
