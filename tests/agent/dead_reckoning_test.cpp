#include "agent/dead_reckoning.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

namespace swarm::agent {
namespace {

DeadReckoningOptions Options() {
  DeadReckoningOptions options;
  options.step_s = 0.032;
  options.rate_sigma_rad_s = 0.5;
  return options;
}

TEST(DeadReckonTest, StraightAheadAtTheLastWheelRates) {
  const DeadReckoningOptions options = Options();
  const WheelRates rates{4.0, 4.0};  // 0.39 m/s with the 0.0975 m wheels
  const ReckonedPose result =
      DeadReckon(Pose2(1.0, 2.0, 0.0), Eigen::Matrix3d::Identity() * 1e-4, rates, 1.0, options);
  EXPECT_NEAR(result.pose[kX], 1.0 + 4.0 * options.geometry.wheel_radius_m, 1e-9);
  EXPECT_NEAR(result.pose[kY], 2.0, 1e-12);
  EXPECT_NEAR(result.pose[kTheta], 0.0, 1e-12);
}

TEST(DeadReckonTest, TurningFollowsTheArc) {
  const DeadReckoningOptions options = Options();
  // Opposite wheels: turning on the spot at 2 r w / b rad/s.
  const WheelRates rates{-2.0, 2.0};
  const double turn_rad_s = 2.0 * options.geometry.wheel_radius_m * 2.0 / options.geometry.wheel_base_m;
  const ReckonedPose result =
      DeadReckon(Pose2::Zero(), Eigen::Matrix3d::Identity() * 1e-4, rates, 0.5, options);
  EXPECT_NEAR(result.pose[kTheta], 0.5 * turn_rad_s, 1e-9);
  EXPECT_NEAR(result.pose.head<2>().norm(), 0.0, 1e-12);
}

TEST(DeadReckonTest, CovarianceGrowsWithTimeEvenAtRest) {
  const DeadReckoningOptions options = Options();
  const Eigen::Matrix3d P0 = Eigen::Matrix3d::Identity() * 1e-4;
  double previous_trace = P0.trace();
  for (const double span_s : {0.1, 0.5, 1.0, 2.0}) {
    const ReckonedPose result = DeadReckon(Pose2::Zero(), P0, WheelRates{}, span_s, options);
    EXPECT_GT(result.covariance.trace(), previous_trace) << span_s;
    EXPECT_TRUE(result.covariance.allFinite());
    EXPECT_NEAR((result.covariance - result.covariance.transpose()).norm(), 0.0, 1e-15);
    EXPECT_GT(result.covariance.ldlt().vectorD().minCoeff(), 0.0);
    previous_trace = result.covariance.trace();
  }
}

TEST(DeadReckonTest, NoRateErrorAndNoMotionKeepsTheEstimate) {
  DeadReckoningOptions options = Options();
  options.rate_sigma_rad_s = 0.0;
  options.motion_noise.floor_variance_m2 = 0.0;
  const Eigen::Matrix3d P0 = Eigen::Matrix3d::Identity() * 1e-4;
  const ReckonedPose result = DeadReckon(Pose2(3.0, -1.0, 0.5), P0, WheelRates{}, 1.0, options);
  EXPECT_TRUE(result.pose.isApprox(Pose2(3.0, -1.0, 0.5)));
  EXPECT_TRUE(result.covariance.isApprox(P0));
}

TEST(DeadReckonTest, ZeroSpanIsTheInput) {
  const Eigen::Matrix3d P0 = Eigen::Matrix3d::Identity() * 2e-4;
  const ReckonedPose result =
      DeadReckon(Pose2(1.0, 1.0, 1.0), P0, WheelRates{3.0, 3.0}, 0.0, Options());
  EXPECT_EQ(result.pose, Pose2(1.0, 1.0, 1.0));
  EXPECT_EQ(result.covariance, P0);
}

TEST(DeadReckonTest, ASpanThatIsNotAWholeNumberOfStepsLandsExactly) {
  const DeadReckoningOptions options = Options();
  const ReckonedPose result = DeadReckon(Pose2::Zero(), Eigen::Matrix3d::Identity() * 1e-4,
                                         WheelRates{1.0, 1.0}, 0.05, options);
  EXPECT_NEAR(result.pose[kX], 0.05 * options.geometry.wheel_radius_m, 1e-12);
}

}  // namespace
}  // namespace swarm::agent
