#include "monitor/recorder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

namespace swarm::monitor {
namespace {

namespace fs = std::filesystem;

// The recorder is driven with the monitor's own sample types only: no DDS, no IDL.
class RecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (fs::temp_directory_path() /
             ("recorder_test_" +
              std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
              ".mcap"))
                .string();
    options_.path = path_;
    options_.scenario = std::string("unit");  // a literal here trips GCC 12's -Wrestrict
    options_.mode = std::string("greedy");
    options_.scan_robot_id = 1;
    options_.step_s = 0.1;
    options_.walls = {{Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1)}};
  }
  void TearDown() override { fs::remove(path_); }

  std::string path_;
  RecorderOptions options_;
  ErrorTracker tracker_{0.1, 10.0};  // every step is sampled
};

TruthSample Truth(int robot_id, int64_t step) {
  return {robot_id, step, 0.1 * static_cast<double>(step), Pose2(0.1 * static_cast<double>(step), 0, 0)};
}

EstimateSample Estimate(int robot_id, int64_t step) {
  EstimateSample e;
  e.robot_id = robot_id;
  e.step = step;
  e.stamp_s = 0.1 * static_cast<double>(step);
  e.pose = Pose2(0.1 * static_cast<double>(step), 0.01, 0);
  e.covariance = Eigen::Matrix3d::Identity() * 1e-3;
  return e;
}

TEST_F(RecorderTest, RecordsEachSampleKindFromPlainTypes) {
  std::string error;
  std::unique_ptr<Recorder> recorder = Recorder::Open(options_, &tracker_, &error);
  ASSERT_NE(recorder, nullptr) << error;
  EXPECT_EQ(recorder->message_count(), 1u);  // the walls
  for (int64_t step = 0; step < 3; ++step) {
    recorder->OnTruth(Truth(1, step));
    recorder->OnEstimate(Estimate(1, step));
  }
  EXPECT_EQ(recorder->message_count(), 7u);

  MapSample map;
  map.robot_id = 1;
  map.step = 2;
  map.width_cells = 2;
  map.height_cells = 3;
  map.resolution_m = 0.5;
  map.confidence.assign(6, 50);
  recorder->OnMap(map);
  EXPECT_EQ(recorder->message_count(), 8u);
  map.confidence.pop_back();  // 5 cells for 2 x 3: not recorded
  recorder->OnMap(map);
  EXPECT_EQ(recorder->message_count(), 8u);

  SensorSample frame;
  frame.robot_id = 1;
  frame.step = 1;
  frame.stamp_s = 0.1;
  frame.lidar_angle_min_rad = -1.0;
  frame.lidar_angle_increment_rad = 0.5;
  frame.lidar_ranges_m = {1.0f, std::numeric_limits<float>::infinity(), 2.0f, 2.5f, 3.0f};
  frame.peer_fix = PeerFixSample{Eigen::Vector2d(0.1, 0.0), 0.05};
  recorder->OnSensorFrame(frame);  // its truth (step 1) is known: scan and peer fix at once
  EXPECT_EQ(recorder->message_count(), 10u);
  frame.robot_id = 2;  // not the recorded robot
  recorder->OnSensorFrame(frame);
  EXPECT_EQ(recorder->message_count(), 10u);

  recorder->OnPeerDetection({1, 2, 1, 0.1, 1.5, 0.2});
  recorder->OnPeerDetection({1, 2, 1, 0.1, std::nan(""), 0.2});  // not drawn
  EXPECT_EQ(recorder->message_count(), 10u);  // waits for the step to settle
  EXPECT_EQ(recorder->Close(), "");
  EXPECT_EQ(recorder->message_count(), 11u);  // one drawing of step 1's detections

  std::ifstream in(path_, std::ios::binary);
  std::string magic(8, '\0');
  in.read(magic.data(), 8);
  EXPECT_EQ(magic, std::string("\x89MCAP0\r\n", 8));
}

}  // namespace
}  // namespace swarm::monitor
