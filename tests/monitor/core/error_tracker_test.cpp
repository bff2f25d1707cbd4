#include "monitor/core/error_tracker.h"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <cmath>

namespace swarm::monitor {
namespace {

constexpr double kStep_s = 0.1;  // every step is sampled at 10 Hz

void AddSample(ErrorTracker* tracker, int robot, int64_t step, const Pose2& truth,
               const Pose2& estimate) {
  tracker->AddTruth(robot, step, static_cast<double>(step) * kStep_s, truth);
  tracker->AddEstimate(robot, step, static_cast<double>(step) * kStep_s, estimate, Eigen::Matrix3d::Identity() * 0.01,
                       0, 0, 0);
}

TEST(ErrorTracker, RelativeErrorIgnoresTheSwarmsCommonFrame) {
  ErrorTracker tracker(kStep_s, 10.0);
  const Pose2 a(0.0, 0.0, 0.0), b(4.0, 0.0, 0.0), c(0.0, 3.0, 0.0);
  // The whole estimated swarm is shifted by (1, 1) and robot c is also 0.3 m off within it.
  const Eigen::Vector3d shift(1.0, 1.0, 0.0);
  for (int64_t step = 0; step < 5; ++step) {
    AddSample(&tracker, 1, step, a, a + shift);
    AddSample(&tracker, 2, step, b, b + shift);
    AddSample(&tracker, 3, step, c, c + shift + Eigen::Vector3d(0.3, 0.0, 0.0));
  }
  const auto stats = tracker.Stats();
  ASSERT_EQ(stats.size(), 3u);
  EXPECT_NEAR(stats.at(1).rmse_m, std::sqrt(2.0), 1e-9);  // absolute: the shift counts
  EXPECT_EQ(stats.at(1).relative_samples, 5);
  // Relative: the shift is gone; c's 0.3 m is shared out by the best fit, but stays the largest.
  for (const int id : {1, 2, 3}) EXPECT_LT(stats.at(id).relative_rmse_m, 0.3);
  EXPECT_GT(stats.at(3).relative_rmse_m, stats.at(1).relative_rmse_m);
  EXPECT_GT(stats.at(3).relative_rmse_m, stats.at(2).relative_rmse_m);
  EXPECT_GT(stats.at(3).relative_rmse_m, 0.1);
}

TEST(ErrorTracker, NeesSplitsIntoPositionAndHeadingParts) {
  ErrorTracker tracker(kStep_s, 10.0);
  const Pose2 truth(1.0, 2.0, 0.5);
  const Pose2 estimate = truth + Eigen::Vector3d(0.1, 0.0, 0.05);
  // x and theta correlated: the parts use the marginal blocks, not the conditional ones, so
  // they do not add up to the full NEES.
  Eigen::Matrix3d P;
  P << 0.01, 0.0, 0.003,  //
      0.0, 0.04, 0.0,     //
      0.003, 0.0, 0.0025;
  tracker.AddTruth(1, 0, 0.0, truth);
  tracker.AddEstimate(1, 0, 0.0, estimate, P, 0, 0, 0);
  ASSERT_EQ(tracker.rows().size(), 1u);
  const ErrorRow& row = tracker.rows().front();
  EXPECT_NEAR(row.position_nees, 0.1 * 0.1 / 0.01, 1e-12);
  EXPECT_NEAR(row.heading_nees, 0.05 * 0.05 / 0.0025, 1e-12);
  const Eigen::Vector3d e(0.1, 0.0, 0.05);
  EXPECT_NEAR(row.nees, e.dot(P.ldlt().solve(e)), 1e-12);
  EXPECT_GT(row.position_nees + row.heading_nees, row.nees + 0.1);
  const auto stats = tracker.Stats();
  EXPECT_NEAR(stats.at(1).position_nees_mean, 1.0, 1e-12);
  EXPECT_NEAR(stats.at(1).heading_nees_mean, 1.0, 1e-12);
}

TEST(ErrorTracker, RelativeErrorNeedsTwoRobots) {
  ErrorTracker tracker(kStep_s, 10.0);
  AddSample(&tracker, 1, 0, Pose2::Zero(), Pose2(0.5, 0.0, 0.0));
  const auto stats = tracker.Stats();
  EXPECT_EQ(stats.at(1).relative_samples, 0);
  EXPECT_TRUE(std::isnan(stats.at(1).relative_rmse_m));
  EXPECT_NEAR(stats.at(1).rmse_m, 0.5, 1e-12);
}

}  // namespace
}  // namespace swarm::monitor
