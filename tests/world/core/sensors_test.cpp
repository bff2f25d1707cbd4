#include "world/core/sensors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "common/geometry/angle.h"

namespace swarm::world {
namespace {

constexpr double kPi = std::numbers::pi;

// Range from the centre of the empty square [-half, half]^2 along world angle `angle`.
double SquareRoomRange(double half, double angle) {
  return half / std::max(std::abs(std::cos(angle)), std::abs(std::sin(angle)));
}

TEST(Lidar, BeamLayoutRunsFromRightToLeft) {
  const LidarOptions options;
  EXPECT_NEAR(LidarBeamAngle(options, 0), -120.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(LidarBeamAngle(options, 333), 0.0, 1e-12);
  EXPECT_NEAR(LidarBeamAngle(options, 666), 120.0 * kPi / 180.0, 1e-12);
}

TEST(Lidar, SquareRoomFromTheCentreMatchesGeometryWithinNoise) {
  Arena room;
  room.half_extent_m = 2.0;
  const std::vector<Segment> segments = room.AllSegments();
  LidarOptions options;
  std::mt19937_64 rng(5);
  for (const double theta : {0.0, 0.3, kPi / 2.0, -2.5}) {
    SCOPED_TRACE(theta);
    const std::vector<float> ranges =
        SimulateLidar(segments, {}, Pose2(0.0, 0.0, theta), options, rng);
    ASSERT_EQ(ranges.size(), 667u);
    double sum_error = 0.0;
    for (int i = 0; i < options.beams; ++i) {
      const double expected = SquareRoomRange(2.0, theta + LidarBeamAngle(options, i));
      const double error = ranges[static_cast<size_t>(i)] - expected;
      ASSERT_LT(std::abs(error), 6.0 * options.range_sigma_m) << "beam " << i;
      sum_error += error;
    }
    EXPECT_LT(std::abs(sum_error / options.beams), 0.005);
  }
}

TEST(Lidar, RangesAreExactWithoutNoiseAndSeeDiscs) {
  Arena room;
  room.half_extent_m = 2.0;
  LidarOptions options;
  options.range_sigma_m = 0.0;
  options.beams = 241;  // 1 deg apart: beam 120 forward, 210 at +90 deg, 30 at -90 deg
  std::mt19937_64 rng(5);
  const std::vector<Disc> discs = {{Eigen::Vector2d(0.0, 1.0), 0.25}};
  // Facing +x, the disc at +y is on the left.
  const std::vector<float> ranges =
      SimulateLidar(room.AllSegments(), discs, Pose2(0.0, 0.0, 0.0), options, rng);
  EXPECT_NEAR(ranges[120], 2.0, 1e-6);
  EXPECT_NEAR(ranges[210], 0.75, 1e-6);
  EXPECT_NEAR(ranges[30], 2.0, 1e-6);
}

TEST(Lidar, NothingInRangeIsInfinityAndTooCloseIsZero) {
  Arena big;  // 7.5 m to every wall from the centre along the axes: beyond 5.6 m
  LidarOptions options;
  options.beams = 3;
  options.fov_rad = kPi / 2.0;
  std::mt19937_64 rng(5);
  const std::vector<float> far =
      SimulateLidar(big.AllSegments(), {}, Pose2(0.0, 0.0, 0.0), options, rng);
  for (const float r : far) EXPECT_EQ(r, std::numeric_limits<float>::infinity());

  Arena tiny;
  tiny.half_extent_m = 0.01;  // every wall closer than min_range_m = 0.02
  const std::vector<float> close =
      SimulateLidar(tiny.AllSegments(), {}, Pose2(0.0, 0.0, 0.0), options, rng);
  for (const float r : close) EXPECT_EQ(r, 0.0f);
}

TEST(Imu, NoiseHasZeroMeanAndSigmaSpread) {
  const ImuOptions options;
  std::mt19937_64 rng(11);
  const int n = 40000;
  const double truth = 3.13;  // near +pi so wrapping is exercised
  double sum = 0.0;
  double sum_squares = 0.0;
  for (int i = 0; i < n; ++i) {
    const double yaw = SimulateImuYaw(truth, options, rng);
    ASSERT_GE(yaw, -kPi);
    ASSERT_LT(yaw, kPi);
    const double error = WrapAngle(yaw - truth);
    sum += error;
    sum_squares += error * error;
  }
  const double mean = sum / n;
  const double std_dev = std::sqrt(sum_squares / n - mean * mean);
  EXPECT_LT(std::abs(mean), 4.0 * options.yaw_sigma_rad / std::sqrt(n));
  EXPECT_NEAR(std_dev, options.yaw_sigma_rad, 0.03 * options.yaw_sigma_rad);
}

TEST(WheelSlip, EncodersAreExactAndTheGroundScales) {
  std::mt19937_64 rng(3);
  WheelSlipOptions exact;
  exact.random_sigma = 0.0;
  const WheelTravel straight = DrawWheelSlip(exact, rng).Travel(2.0, -1.0, 0.1);
  EXPECT_DOUBLE_EQ(straight.left_m, 0.2);
  EXPECT_DOUBLE_EQ(straight.right_m, -0.1);

  WheelSlipOptions sand = exact;
  sand.left_scale = 0.5;
  sand.right_scale = 0.8;
  const WheelTravel scaled = DrawWheelSlip(sand, rng).Travel(2.0, 2.0, 0.1);
  EXPECT_DOUBLE_EQ(scaled.left_m, 0.1);
  EXPECT_DOUBLE_EQ(scaled.right_m, 0.16);
}

TEST(WheelSlip, RandomSlipIsUnbiasedWithSigmaSpread) {
  const WheelSlipOptions options;
  std::mt19937_64 rng(3);
  const int n = 40000;
  double sum = 0.0;
  double sum_squares = 0.0;
  for (int i = 0; i < n; ++i) {
    const double factor = DrawWheelSlip(options, rng).Travel(1.0, 1.0, 1.0).left_m;
    sum += factor;
    sum_squares += factor * factor;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 1.0, 4.0 * options.random_sigma / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum_squares / n - mean * mean), options.random_sigma,
              0.03 * options.random_sigma);
}

TEST(PeerFix, IsTruthPlusSigmaNoisePerAxis) {
  const PeerFixOptions options;
  std::mt19937_64 rng(9);
  const Pose2 truth(1.0, -2.0, 0.5);
  const int n = 20000;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Vector2d sum_squares = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d error = SimulatePeerFix(truth, options, rng) - truth.head<2>();
    sum += error;
    sum_squares += error.cwiseProduct(error);
  }
  for (int axis = 0; axis < 2; ++axis) {
    EXPECT_LT(std::abs(sum[axis] / n), 4.0 * options.sigma_m / std::sqrt(n));
    EXPECT_NEAR(std::sqrt(sum_squares[axis] / n), options.sigma_m, 0.03 * options.sigma_m);
  }
}

}  // namespace
}  // namespace swarm::world
