#include "replay/core/replay_timeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace swarm::replay {
namespace {

using datasets::MeasurementSample;
using datasets::MrclamDataset;
using datasets::OdometrySample;
using datasets::RobotLog;
using datasets::TruthSample;

// Two robots (subjects 1, 2) and one landmark (subject 6); robot 1's first command at
// t = 100 s, robot 2's at 100.5 s; truth at 100 Hz from 99 s to 110 s.
MrclamDataset TwoRobots() {
  MrclamDataset dataset;
  dataset.folder = "fake";
  for (const int subject : {1, 2}) {
    RobotLog log;
    log.subject = subject;
    const double first = subject == 1 ? 100.0 : 100.5;
    for (int i = 0; i <= 200; ++i) {
      const double t = first + i / 20.0;
      log.odometry.push_back({t, t < 101.0 ? 0.0 : 0.2, t < 101.0 ? 0.0 : 0.1});
    }
    for (int i = 0; i <= 1100; ++i) {
      log.truth.push_back({99.0 + i / 100.0, static_cast<double>(subject), 0.0, 0.5});
    }
    dataset.robots.push_back(log);
  }
  dataset.landmarks.push_back({6, 3.0, 4.0, 0.001, 0.002});
  return dataset;
}

ReplayOptions Options() {
  ReplayOptions options;
  options.step_s = 0.1;
  return options;
}

TEST(ReplayTimelineTest, StepZeroIsTheFirstCommandAndTheEndTheLastCommonOne) {
  const ReplayBuildResult built = BuildReplayTimeline(TwoRobots(), Options());
  ASSERT_TRUE(built.timeline) << built.error;
  const ReplayTimeline& timeline = *built.timeline;
  EXPECT_DOUBLE_EQ(timeline.start_time_s, 100.0);
  // Robot 1's log ends at 110 s, robot 2's at 110.5 s: 10 s of steps of 0.1 s.
  EXPECT_EQ(timeline.last_step, 100);
  ASSERT_EQ(timeline.robots.size(), 2u);
  EXPECT_DOUBLE_EQ(timeline.robots[1].first_odometry_s, 0.5);
  EXPECT_EQ(timeline.robots[0].start, Pose2(1.0, 0.0, 0.5));
  ASSERT_EQ(timeline.landmarks.count(6), 1u);
}

TEST(ReplayTimelineTest, VelocityIsTheTimeWeightedMeanOverTheStep) {
  MrclamDataset dataset = TwoRobots();
  // Robot 1: 0.2 m/s from 100.00 to 100.03, then 0.5 m/s: the step (100.0, 100.1] holds
  // 0.2 * 0.03 + 0.5 * 0.07 = 0.041 m.
  auto& odometry = dataset.robots[0].odometry;
  odometry = {{100.0, 0.2, -0.1}, {100.03, 0.5, 0.3}, {110.0, 0.5, 0.3}};
  const ReplayBuildResult built = BuildReplayTimeline(dataset, Options());
  ASSERT_TRUE(built.timeline) << built.error;
  const ReplayRobot& robot = built.timeline->robots[0];
  EXPECT_DOUBLE_EQ(robot.frames[0].interval_s, 0.0);
  EXPECT_NEAR(robot.frames[1].velocity_m_s, 0.41, 1e-9);
  EXPECT_NEAR(robot.frames[1].turn_rate_rad_s, (-0.1 * 0.03 + 0.3 * 0.07) / 0.1, 1e-9);
  EXPECT_NEAR(robot.frames[2].velocity_m_s, 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(robot.frames[2].interval_s, 0.1);
}

TEST(ReplayTimelineTest, ARobotStandsStillBeforeItsFirstCommand) {
  MrclamDataset dataset = TwoRobots();
  dataset.robots[1].odometry = {{100.55, 1.0, 0.0}, {110.0, 1.0, 0.0}};
  const ReplayBuildResult built = BuildReplayTimeline(dataset, Options());
  ASSERT_TRUE(built.timeline) << built.error;
  const ReplayRobot& robot = built.timeline->robots[1];
  EXPECT_DOUBLE_EQ(robot.frames[5].velocity_m_s, 0.0);          // (100.4, 100.5]
  EXPECT_NEAR(robot.frames[6].velocity_m_s, 0.5, 1e-9);         // half of (100.5, 100.6]
  EXPECT_NEAR(robot.frames[7].velocity_m_s, 1.0, 1e-9);
}

TEST(ReplayTimelineTest, ReadingsGoToTheNearestStepAndMisreadsAreCounted) {
  MrclamDataset dataset = TwoRobots();
  auto& measurements = dataset.robots[0].measurements;
  measurements = {
      {100.04, 14, 2, 1.5, 0.1},    // robot 2, step 0
      {100.06, 14, 2, 1.6, 0.1},    // robot 2, step 1
      {100.07, 63, 6, 2.0, -0.2},   // landmark 6, step 1
      {100.08, 63, 6, 2.1, -0.2},   // landmark 6 again in step 1: duplicate
      {100.2, 5, 1, 1.0, 0.0},      // its own barcode
      {100.3, 63, 6, 0.05, 0.0},    // too close
      {200.0, 63, 6, 2.0, 0.0},     // after the end
  };
  dataset.robots[0].unknown_barcodes[99] = 3;
  const ReplayBuildResult built = BuildReplayTimeline(dataset, Options());
  ASSERT_TRUE(built.timeline) << built.error;
  const ReplayRobot& robot = built.timeline->robots[0];
  ASSERT_EQ(robot.frames[0].robots.size(), 1u);
  EXPECT_EQ(robot.frames[0].robots[0].subject, 2);
  ASSERT_EQ(robot.frames[1].robots.size(), 1u);
  EXPECT_DOUBLE_EQ(robot.frames[1].robots[0].range_m, 1.6);
  ASSERT_EQ(robot.frames[1].landmarks.size(), 1u);
  EXPECT_DOUBLE_EQ(robot.frames[1].landmarks[0].range_m, 2.0);
  EXPECT_EQ(robot.sightings.used_robot, 2);
  EXPECT_EQ(robot.sightings.used_landmark, 1);
  EXPECT_EQ(robot.sightings.duplicate, 1);
  EXPECT_EQ(robot.sightings.own_barcode, 1);
  EXPECT_EQ(robot.sightings.out_of_range, 1);
  EXPECT_EQ(robot.sightings.outside_window, 1);
  EXPECT_EQ(robot.sightings.unknown_barcode, 3);
}

TEST(ReplayTimelineTest, DelaysShiftCommandsLaterAndReadingsEarlier) {
  MrclamDataset dataset = TwoRobots();
  dataset.robots[0].odometry = {{100.0, 0.0, 0.0}, {100.5, 1.0, 0.0}, {110.0, 1.0, 0.0}};
  dataset.robots[0].measurements = {{100.56, 63, 6, 2.0, 0.1}};
  ReplayOptions options = Options();
  options.odometry_delay_s = 0.15;
  options.camera_latency_s = 0.04;
  const ReplayBuildResult built = BuildReplayTimeline(dataset, options);
  ASSERT_TRUE(built.timeline) << built.error;
  const ReplayRobot& robot = built.timeline->robots[0];
  // The step to 1 m/s acts at 100.65 s: half of (100.6, 100.7].
  EXPECT_NEAR(robot.frames[6].velocity_m_s, 0.0, 1e-9);
  EXPECT_NEAR(robot.frames[7].velocity_m_s, 0.5, 1e-9);
  // Taken at 100.52 s: step 5, not 6.
  EXPECT_EQ(robot.frames[5].landmarks.size(), 1u);
  EXPECT_TRUE(robot.frames[6].landmarks.empty());
}

TEST(ReplayTimelineTest, TheRangeBiasDependsOnBearingAndTarget) {
  MrclamDataset dataset = TwoRobots();
  dataset.robots[0].measurements = {{100.5, 63, 6, 2.0, 0.5}, {100.5, 14, 2, 2.0, 0.5}};
  ReplayOptions options = Options();
  options.range_bias_m[0] = 0.1;
  options.range_bias_m[1] = 0.2;
  options.range_bias_m[2] = -0.4;
  options.robot_range_bias_m = 0.05;
  const ReplayBuildResult built = BuildReplayTimeline(dataset, options);
  ASSERT_TRUE(built.timeline) << built.error;
  const ReplayFrame& frame = built.timeline->robots[0].frames[5];
  ASSERT_EQ(frame.landmarks.size(), 1u);
  ASSERT_EQ(frame.robots.size(), 1u);
  EXPECT_NEAR(frame.landmarks[0].range_m, 2.0 - (0.1 + 0.1 - 0.1), 1e-12);
  EXPECT_NEAR(frame.robots[0].range_m, 2.0 - 0.1 - 0.05, 1e-12);
}

TEST(ReplayTimelineTest, ARobotNotReplayedIsLeftOut) {
  MrclamDataset dataset = TwoRobots();
  dataset.robots[0].measurements = {{100.5, 14, 2, 1.5, 0.1}};
  const ReplayBuildResult built = BuildReplayTimeline(dataset, Options(), {1});
  ASSERT_TRUE(built.timeline) << built.error;
  ASSERT_EQ(built.timeline->robots.size(), 1u);
  EXPECT_EQ(built.timeline->robots[0].sightings.not_replayed, 1);
}

TEST(ReplayTimelineTest, TruthEndsWhereTheDatasetsDoesAndGapsAreNotBridged) {
  MrclamDataset dataset = TwoRobots();
  auto& truth = dataset.robots[0].truth;
  // Truth ends at 105 s, with a 0.5 s hole from 102.0 to 102.5.
  std::erase_if(truth, [](const TruthSample& s) {
    return s.t_s > 105.0 + 1e-9 || (s.t_s > 102.0 + 1e-9 && s.t_s < 102.5 - 1e-9);
  });
  const ReplayBuildResult built = BuildReplayTimeline(dataset, Options());
  ASSERT_TRUE(built.timeline) << built.error;
  const ReplayRobot& robot = built.timeline->robots[0];
  EXPECT_TRUE(robot.frames[20].truth);   // 102.0
  EXPECT_FALSE(robot.frames[22].truth);  // 102.2: inside the hole
  EXPECT_TRUE(robot.frames[25].truth);   // 102.5
  EXPECT_TRUE(robot.frames[50].truth);   // 105.0
  EXPECT_FALSE(robot.frames[51].truth);
  EXPECT_EQ(robot.truth_steps, 51 - 4);
  EXPECT_NEAR(robot.truth_end_s, 5.0, 1e-9);
}

TEST(ReplayTimelineTest, HeadingIsInterpolatedAcrossTheWrap) {
  const std::vector<TruthSample> truth = {{0.0, 0.0, 0.0, 3.1}, {0.01, 1.0, 2.0, -3.1}};
  const auto pose = InterpolateTruth(truth, 0.005, 0.1);
  ASSERT_TRUE(pose);
  EXPECT_NEAR((*pose)[kX], 0.5, 1e-12);
  EXPECT_NEAR((*pose)[kY], 1.0, 1e-12);
  EXPECT_NEAR(std::abs((*pose)[kTheta]), std::numbers::pi, 1e-9);
  EXPECT_FALSE(InterpolateTruth(truth, 0.02, 0.1));
  EXPECT_FALSE(InterpolateTruth(truth, 0.005, 0.001));  // the samples are too far apart
}

TEST(ReplayTimelineTest, NoTruthAtTheStartIsAnErrorNamingTheFile) {
  MrclamDataset dataset = TwoRobots();
  std::erase_if(dataset.robots[1].truth, [](const TruthSample& s) { return s.t_s < 101.0; });
  const ReplayBuildResult built = BuildReplayTimeline(dataset, Options());
  ASSERT_FALSE(built.timeline);
  EXPECT_NE(built.error.find("Robot2_Groundtruth.dat"), std::string::npos) << built.error;
  EXPECT_NE(built.error.find("start pose"), std::string::npos) << built.error;
}

TEST(ReplayTimelineTest, AnUnknownRobotIsAnError) {
  const ReplayBuildResult built = BuildReplayTimeline(TwoRobots(), Options(), {7});
  ASSERT_FALSE(built.timeline);
  EXPECT_NE(built.error.find("no robot 7"), std::string::npos) << built.error;
}

TEST(ReplayTimelineTest, TheOffsetAndDurationCutTheWindow) {
  ReplayOptions options = Options();
  options.start_offset_s = 2.0;
  options.duration_s = 3.0;
  const ReplayBuildResult built = BuildReplayTimeline(TwoRobots(), options);
  ASSERT_TRUE(built.timeline) << built.error;
  EXPECT_DOUBLE_EQ(built.timeline->start_time_s, 102.0);
  EXPECT_EQ(built.timeline->last_step, 30);
  // Both robots drive at 0.2 m/s from 101 s on.
  EXPECT_NEAR(built.timeline->robots[0].frames[1].velocity_m_s, 0.2, 1e-9);
}

}  // namespace
}  // namespace swarm::replay
