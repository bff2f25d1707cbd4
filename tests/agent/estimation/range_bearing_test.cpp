#include "agent/core/estimation/range_bearing.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>
#include <vector>

#include "agent/core/estimation/pose_ekf.h"
#include "common/geometry/angle.h"
#include "tests/agent/estimation/monte_carlo.h"

namespace swarm::estimation {
namespace {

Eigen::Vector2d H(const Pose2& detector, const Pose2& target) {
  return LinearizeRangeBearing(detector, target).predicted;
}

TEST(RangeBearing, PredictsRangeAndBearingInTheDetectorFrame) {
  const auto l = LinearizeRangeBearing(Pose2(1.0, 1.0, std::numbers::pi / 2), Pose2(1.0, 3.0, 0.0));
  EXPECT_NEAR(l.predicted[0], 2.0, 1e-12);
  EXPECT_NEAR(l.predicted[1], 0.0, 1e-12);  // straight ahead
}

TEST(RangeBearing, JacobiansMatchFiniteDifferences) {
  const Pose2 detector(0.3, -1.2, 2.9);  // near the +-pi cut on purpose
  const Pose2 target(-1.1, 0.4, -0.7);
  const auto l = LinearizeRangeBearing(detector, target);
  constexpr double kStep = 1e-6;
  for (int j = 0; j < 3; ++j) {
    Pose2 d_plus = detector, d_minus = detector, t_plus = target, t_minus = target;
    d_plus[j] += kStep;
    d_minus[j] -= kStep;
    t_plus[j] += kStep;
    t_minus[j] -= kStep;
    Eigen::Vector2d by_detector = (H(d_plus, target) - H(d_minus, target)) / (2 * kStep);
    Eigen::Vector2d by_target = (H(detector, t_plus) - H(detector, t_minus)) / (2 * kStep);
    by_detector[1] = WrapAngle(by_detector[1] * 2 * kStep) / (2 * kStep);
    by_target[1] = WrapAngle(by_target[1] * 2 * kStep) / (2 * kStep);
    EXPECT_TRUE(l.by_detector.col(j).isApprox(by_detector, 1e-6)) << "column " << j;
    EXPECT_LT((l.by_target.col(j) - by_target).norm(), 1e-6) << "column " << j;
  }
}

PeerSightingInput Sighting(const Pose2& detector, const Pose2& target, double other_sigma) {
  PeerSightingInput input;
  input.range_bearing = H(detector, target);
  input.sensor_covariance = Eigen::Vector2d(0.02 * 0.02, 0.01 * 0.01).asDiagonal();
  input.other_pose = detector;
  input.other_covariance = Eigen::Matrix3d::Identity() * other_sigma * other_sigma;
  return input;
}

TEST(RangeBearing, SendersUncertaintyWidensTheMeasurement) {
  const Pose2 detector(0.0, 0.0, 0.0), target(2.0, 0.0, 0.0);
  const Measurement sure = MakeTargetSideMeasurement(Sighting(detector, target, 1e-4), target, "a");
  const Measurement unsure = MakeTargetSideMeasurement(Sighting(detector, target, 0.3), target, "b");
  EXPECT_GT(unsure.R.trace(), 10.0 * sure.R.trace());
  EXPECT_TRUE((unsure.R - unsure.R_shared).isApprox(sure.R - sure.R_shared));
}

TEST(RangeBearing, StackedUpdateWithZeroOneAndManyPeers) {
  const Pose2 truth(1.0, 2.0, 0.3);
  const Eigen::Matrix3d P0 = Eigen::Vector3d(0.25, 0.25, 0.01).asDiagonal();
  const Pose2 guess = truth + Pose2(0.3, -0.2, 0.0);
  std::vector<Pose2> peers = {Pose2(3.0, 2.0, 0.0), Pose2(1.0, 5.0, 1.0), Pose2(-1.0, 0.0, 2.0),
                              Pose2(4.0, 4.0, -1.0), Pose2(0.0, 4.0, 0.5)};
  double previous_trace = P0.trace();
  for (size_t k = 0; k <= peers.size(); ++k) {
    PoseEkf ekf(guess, P0);
    std::vector<Measurement> measurements;
    for (size_t i = 0; i < k; ++i) {
      measurements.push_back(MakeTargetSideMeasurement(Sighting(peers[i], truth, 0.01), guess, "p"));
    }
    const CorrectionReport report = ekf.Correct(measurements, 0.9999);
    EXPECT_EQ(report.fused, static_cast<int>(k));
    if (k == 0) {
      EXPECT_TRUE(ekf.covariance().isApprox(P0));
      continue;
    }
    EXPECT_LT(ekf.covariance().trace(), previous_trace) << k << " peers";
    previous_trace = ekf.covariance().trace();
    if (k >= 2) {
      EXPECT_LT((ekf.state().head<2>() - truth.head<2>()).norm(), 0.05) << k << " peers";
    }
  }
}

TEST(RangeBearing, OutlierIsGatedAndCounted) {
  const Pose2 truth(1.0, 2.0, 0.3);
  PoseEkf ekf(truth, Eigen::Matrix3d::Identity() * 1e-4);
  PeerSightingInput input = Sighting(Pose2(3.0, 2.0, 0.0), truth, 0.01);
  input.range_bearing[0] += 1.5;  // a sighting of some other robot, or a forged sample
  const Measurement outlier = MakeTargetSideMeasurement(input, truth, "p");
  const CorrectionReport report = ekf.Correct(std::span<const Measurement>(&outlier, 1));
  EXPECT_EQ(report.gated, 1);
  EXPECT_EQ(report.fused, 0);
  EXPECT_TRUE(ekf.state().isApprox(truth));
  EXPECT_EQ(ekf.CorrectBySplitCi(std::span<const Measurement>(&outlier, 1)).gated, 1);
}

TEST(RangeBearing, NonFiniteSenderIsRejectedNotFused) {
  const Pose2 truth(1.0, 2.0, 0.3);
  PoseEkf ekf(truth, Eigen::Matrix3d::Identity() * 1e-2);
  PeerSightingInput input = Sighting(Pose2(3.0, 2.0, 0.0), truth, 0.01);
  input.other_pose[0] = std::nan("");
  const Measurement forged = MakeTargetSideMeasurement(input, truth, "p");
  EXPECT_EQ(ekf.Correct(std::span<const Measurement>(&forged, 1)).rejected_invalid, 1);
  EXPECT_EQ(ekf.CorrectBySplitCi(std::span<const Measurement>(&forged, 1)).rejected_invalid, 1);
  EXPECT_TRUE(ekf.state().allFinite());
}

// Two robots that keep exchanging: the peer's estimate is a copy of ours (fully correlated).
// Naive fusion believes it learnt something and shrinks P; covariance intersection does not
// claim more than it knows.
TEST(CovarianceIntersectionUpdate, StaysConsistentWhenThePeerEchoesUs) {
  const Pose2 estimate(0.0, 0.0, 0.0);
  const Eigen::Matrix3d P = Eigen::Vector3d(0.04, 0.04, 1e-4).asDiagonal();
  const auto echo = [&] {
    Measurement m = MakePositionFix(estimate.head<2>(), P.topLeftCorner<2, 2>(), "echo");
    m.R_shared = m.R;  // all of it is our own information coming back
    return m;
  };
  PoseEkf naive(estimate, P), ci(estimate, P);
  for (int round = 0; round < 10; ++round) {
    const Measurement m = echo();
    naive.Correct(std::span<const Measurement>(&m, 1));
    ci.CorrectBySplitCi(std::span<const Measurement>(&m, 1));
  }
  // The true error covariance is still P: nothing independent was ever measured.
  EXPECT_LT(naive.covariance()(0, 0), 0.1 * P(0, 0));
  EXPECT_GE(ci.covariance()(0, 0), P(0, 0) * (1.0 - 1e-6));
}

TEST(CovarianceIntersectionUpdate, IndependentSensorNoiseStillInforms) {
  const Pose2 estimate(0.0, 0.0, 0.0);
  const Eigen::Matrix3d P = Eigen::Vector3d(0.04, 0.04, 1e-4).asDiagonal();
  Measurement m = MakePositionFix(Eigen::Vector2d(0.01, 0.0), Eigen::Matrix2d::Identity() * 4e-4, "fix");
  m.R_shared = Eigen::Matrix2d::Identity() * 1e-6;  // almost all independent
  PoseEkf ci(estimate, P);
  EXPECT_EQ(ci.CorrectBySplitCi(std::span<const Measurement>(&m, 1)).fused, 1);
  EXPECT_LT(ci.covariance()(0, 0), 0.05 * P(0, 0));
}


// One peer's estimate reaches us by two routes in one step: its detection of us (target side)
// and our sighting of it (detector side). Its error echoes ours (it fused us before). Grouped,
// the two are one split-CI update whose P covers the real error; stacked naively they are not.
TEST(CovarianceIntersectionUpdate, OnePeerByTwoRoutesIsOneConsistentUpdate) {
  const Pose2 us_true(0.0, 0.0, 0.2), peer_true(2.0, 0.6, -1.0);
  const Eigen::Matrix3d P_us = Eigen::Vector3d(0.01, 0.01, 1e-4).asDiagonal();
  const Eigen::Matrix2d R_sensor = Eigen::Vector2d(4e-4, 1e-4).asDiagonal();
  // e_peer = 0.9 e_us + independent part: strongly correlated with us.
  const Eigen::Matrix3d independent = Eigen::Vector3d(1e-3, 1e-3, 1e-5).asDiagonal();
  const Eigen::Matrix3d P_peer = 0.81 * P_us + independent;
  const Eigen::Matrix3d L_us = P_us.llt().matrixL();
  const Eigen::Matrix3d L_ind = independent.llt().matrixL();
  const Eigen::Matrix2d L_sensor = R_sensor.llt().matrixL();
  testing::NormalDraws draw(11);
  constexpr int kTrials = 2000;
  double ci_sum = 0.0, naive_sum = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Vector3d e_us = L_us * draw(3);
    const Pose2 us = us_true + e_us;
    const Pose2 peer = peer_true + 0.9 * e_us + L_ind * draw(3);
    PeerSightingInput saw_us{H(peer_true, us_true) + L_sensor * draw(2), R_sensor, peer, P_peer};
    PeerSightingInput we_saw{H(us_true, peer_true) + L_sensor * draw(2), R_sensor, peer, P_peer};
    saw_us.range_bearing[1] = WrapAngle(saw_us.range_bearing[1]);
    we_saw.range_bearing[1] = WrapAngle(we_saw.range_bearing[1]);
    const std::vector<Measurement> both = {MakeTargetSideMeasurement(saw_us, us, "saw_us"),
                                           MakeDetectorSideMeasurement(we_saw, us, "we_saw")};
    PoseEkf ci(us, P_us), naive(us, P_us);
    const CorrectionReport report =
        ci.CorrectBySplitCi(both, 1.0, {.joint_per_source = true});
    ASSERT_EQ(report.fused, 2);
    naive.Correct(both, 1.0);
    ci_sum += testing::PoseNees(ci, us_true);
    naive_sum += testing::PoseNees(naive, us_true);
  }
  // Mean of 2000 3-dof NEES samples: about 3 +- 0.1 when honest, less when conservative.
  EXPECT_LT(ci_sum / kTrials, 3.2);
  EXPECT_GT(naive_sum / kTrials, 3.5);
}

// Two peers' estimates: grouping by source makes two groups of one, which is split CI per
// measurement to the bit.
TEST(CovarianceIntersectionUpdate, DifferentSourcesAreSeparateUpdates) {
  const Pose2 us(0.0, 0.0, 0.0);
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() * 0.01;
  const Eigen::Matrix2d R = Eigen::Vector2d(4e-4, 1e-4).asDiagonal();
  const Pose2 a(2.0, 0.0, 0.0), b(0.0, 2.0, 0.0);
  const std::vector<Measurement> mixed = {
      MakeDetectorSideMeasurement({H(us, a) + Eigen::Vector2d(0.03, 0.0), R, a, P}, us, "a"),
      MakeDetectorSideMeasurement({H(us, b), R, b, P * 2.0}, us, "b")};
  PoseEkf grouped(us, P), per_measurement(us, P);
  const CorrectionReport report =
      grouped.CorrectBySplitCi(mixed, 0.99, {.joint_per_source = true});
  EXPECT_EQ(report.fused, 2);
  EXPECT_EQ(report.rejected_invalid, 0);
  EXPECT_EQ(per_measurement.CorrectBySplitCi(mixed, 0.99).fused, 2);
  EXPECT_EQ(grouped.state(), per_measurement.state());
  EXPECT_EQ(grouped.covariance(), per_measurement.covariance());
  EXPECT_GT((grouped.state() - us).norm(), 1e-4);
}

}  // namespace
}  // namespace swarm::estimation
