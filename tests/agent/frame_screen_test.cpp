#include "agent/frame_screen.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace swarm::agent {
namespace {

swarm_msg_SensorFrame Frame(int64_t step, int robot_id = 3) {
  swarm_msg_SensorFrame frame{};
  frame.robot_id = robot_id;
  frame.step = step;
  frame.stamp_s = 0.032 * static_cast<double>(step);
  frame.encoder_left_rad = 0.1 * static_cast<double>(step);
  frame.encoder_right_rad = 0.1 * static_cast<double>(step);
  frame.lidar_angle_increment_rad = 0.01;
  return frame;
}

TEST(FrameScreenTest, AcceptsAnIncreasingStreamWithGaps) {
  FrameScreen screen(3);
  for (const int64_t step : {0, 1, 2, 7, 8, 100}) {
    EXPECT_TRUE(screen.Check(Frame(step)).accepted()) << step;
  }
  EXPECT_EQ(screen.accepted(), 6);
  EXPECT_EQ(screen.rejected_total(), 0);
  EXPECT_EQ(screen.last_step(), 100);
}

TEST(FrameScreenTest, CountsDuplicatesOutOfOrderAndForeignFrames) {
  FrameScreen screen(3);
  ASSERT_TRUE(screen.Check(Frame(10)).accepted());
  EXPECT_EQ(screen.Check(Frame(10)).rejection, FrameRejection::kDuplicate);
  EXPECT_EQ(screen.Check(Frame(9)).rejection, FrameRejection::kOutOfOrder);
  EXPECT_EQ(screen.Check(Frame(11, 4)).rejection, FrameRejection::kWrongRobot);
  EXPECT_TRUE(screen.Check(Frame(11)).accepted());  // the refusals did not move "last"
  EXPECT_EQ(screen.rejected(FrameRejection::kDuplicate), 1);
  EXPECT_EQ(screen.rejected(FrameRejection::kOutOfOrder), 1);
  EXPECT_EQ(screen.rejected(FrameRejection::kWrongRobot), 1);
  EXPECT_EQ(screen.rejected_total(), 3);
}

TEST(FrameScreenTest, RefusesNonFiniteScalarsAndKeepsTheLastGoodFrame) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  FrameScreen screen(3);
  ASSERT_TRUE(screen.Check(Frame(1)).accepted());
  for (double swarm_msg_SensorFrame::*field :
       {&swarm_msg_SensorFrame::stamp_s, &swarm_msg_SensorFrame::encoder_left_rad,
        &swarm_msg_SensorFrame::encoder_right_rad, &swarm_msg_SensorFrame::imu_yaw_rad,
        &swarm_msg_SensorFrame::lidar_angle_min_rad,
        &swarm_msg_SensorFrame::lidar_angle_increment_rad}) {
    for (const double bad : {nan, inf, -inf}) {
      swarm_msg_SensorFrame frame = Frame(2);
      frame.*field = bad;
      EXPECT_EQ(screen.Check(frame).rejection, FrameRejection::kNonFinite);
    }
  }
  EXPECT_EQ(screen.rejected(FrameRejection::kNonFinite), 18);
  EXPECT_TRUE(screen.Check(Frame(2)).accepted());
}

TEST(FrameScreenTest, RefusesAStampThatDoesNotAdvance) {
  FrameScreen screen(3);
  ASSERT_TRUE(screen.Check(Frame(5)).accepted());
  swarm_msg_SensorFrame frame = Frame(6);
  frame.stamp_s = Frame(5).stamp_s;
  EXPECT_EQ(screen.Check(frame).rejection, FrameRejection::kStampNotIncreasing);
}

TEST(FrameScreenTest, NanBeamMakesTheScanUnusableButNotTheFrame) {
  FrameScreen screen(3);
  std::vector<float> ranges = {1.0f, std::numeric_limits<float>::infinity(), 2.0f};
  swarm_msg_SensorFrame frame = Frame(1);
  frame.lidar_ranges_m._buffer = ranges.data();
  frame.lidar_ranges_m._length = static_cast<uint32_t>(ranges.size());
  const FrameScreen::Verdict clean = screen.Check(frame);
  EXPECT_TRUE(clean.accepted());
  EXPECT_TRUE(clean.scan_usable);  // +inf is "no return", a valid reading

  ranges[2] = std::numeric_limits<float>::quiet_NaN();
  frame.step = 2;
  frame.stamp_s = 0.064;
  const FrameScreen::Verdict faulty = screen.Check(frame);
  EXPECT_TRUE(faulty.accepted());
  EXPECT_FALSE(faulty.scan_usable);
  EXPECT_EQ(screen.unusable_scans(), 1);
}

}  // namespace
}  // namespace swarm::agent
