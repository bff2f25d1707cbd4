#include "agent/core/estimation/joint_pose_ekf.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "agent/core/estimation/range_bearing.h"
#include "common/geometry/angle.h"
#include "tests/agent/estimation/scaled_terrain.h"

namespace swarm::estimation {
namespace {

TEST(JointPoseEkf, RangeBearingCorrelatesTheTwoRobots) {
  const Pose2 a(0.0, 0.0, 0.0), b(2.0, 0.0, 0.0);
  JointPoseEkf ekf({a, b}, {Eigen::Matrix3d::Identity() * 1e-6, Eigen::Matrix3d::Identity() * 0.04});
  JointObservation seen{JointObservation::Kind::kRangeBearing, 0, 1,
                        LinearizeRangeBearing(a, Pose2(2.1, 0.05, 0.0)).predicted,
                        Eigen::Vector2d(4e-4, 1e-4).asDiagonal()};
  const CorrectionReport report = ekf.Correct(std::span<const JointObservation>(&seen, 1));
  EXPECT_EQ(report.fused, 1);
  // Robot b moved toward the measured (2.1, 0.05); robot a, nearly certain, barely moved.
  EXPECT_NEAR(ekf.pose(1)[kX], 2.1, 0.02);
  EXPECT_NEAR(ekf.pose(1)[kY], 0.05, 0.02);
  EXPECT_LT((ekf.pose(0) - a).norm(), 1e-4);
  const Eigen::Matrix3d P_b = ekf.covariance(1);
  EXPECT_LT(P_b(0, 0) + P_b(1, 1), 0.01);  // its heading is not observed
}

TEST(JointPoseEkf, PredictMovesOnlyThatRobot) {
  JointPoseEkf ekf({Pose2::Zero(), Pose2(1.0, 1.0, 0.0)},
                   {Eigen::Matrix3d::Identity() * 0.01, Eigen::Matrix3d::Identity() * 0.01});
  const MotionPrediction prediction =
      PredictMotion(Pose2::Zero(), {1.0, 1.0}, DiffDriveGeometry{}, MotionNoiseOptions{});
  ekf.Predict(0, prediction);
  EXPECT_TRUE(ekf.pose(0).isApprox(prediction.mean));
  EXPECT_TRUE(ekf.pose(1).isApprox(Pose2(1.0, 1.0, 0.0)));
  EXPECT_TRUE(ekf.covariance(1).isApprox(Eigen::Matrix3d::Identity() * 0.01));
}

TEST(JointPoseEkf, BadObservationsAreRejected) {
  JointPoseEkf ekf({Pose2::Zero(), Pose2(1.0, 0.0, 0.0)},
                   {Eigen::Matrix3d::Identity() * 0.01, Eigen::Matrix3d::Identity() * 0.01});
  const std::vector<JointObservation> bad = {
      {JointObservation::Kind::kRangeBearing, 0, 7, Eigen::Vector2d(1, 0), Eigen::Matrix2d::Identity()},
      {JointObservation::Kind::kHeading, 0, -1, Eigen::VectorXd::Constant(1, std::nan("")),
       Eigen::MatrixXd::Identity(1, 1)}};
  EXPECT_EQ(ekf.Correct(bad).rejected_invalid, 2);
  EXPECT_TRUE(ekf.pose(0).allFinite());
}

// A zero or indefinite R (a fix with sigma 0, a forged sample) is refused like PoseEkf does.
TEST(JointPoseEkf, CovarianceThatIsNotPositiveDefiniteIsRejected) {
  JointPoseEkf ekf({Pose2::Zero(), Pose2(1.0, 0.0, 0.0)},
                   {Eigen::Matrix3d::Identity() * 0.01, Eigen::Matrix3d::Identity() * 0.01});
  const Eigen::Matrix3d P0_before = ekf.covariance(0), P1_before = ekf.covariance(1);
  const std::vector<JointObservation> bad = {
      {JointObservation::Kind::kPositionFix, 0, -1, Eigen::Vector2d(0.01, 0.0),
       Eigen::Matrix2d::Zero()},
      {JointObservation::Kind::kPositionFix, 1, -1, Eigen::Vector2d(1.0, 0.0),
       Eigen::Vector2d(1e-4, -1e-4).asDiagonal().toDenseMatrix()},
      {JointObservation::Kind::kHeading, 0, -1, Eigen::VectorXd::Zero(1),
       Eigen::MatrixXd::Identity(2, 2) * 1e-4}};
  const CorrectionReport report = ekf.Correct(bad);
  EXPECT_EQ(report.rejected_invalid, 3);
  EXPECT_EQ(report.fused, 0);
  EXPECT_TRUE(ekf.covariance(0).isApprox(P0_before));
  EXPECT_TRUE(ekf.covariance(1).isApprox(P1_before));
}


// A robot drives on terrain whose wheels have a constant scale error drawn from the prior,
// with a heading measurement every step and a position fix every 100 steps. A white Q cannot
// describe the bias; the consider states do, so their P covers the real error.
double MeanNeesOverTrials(double consider_sigma, double white_scale_sigma) {
  constexpr double kBiasSigma = 0.0125;
  constexpr int kTrials = 200, kSteps = 600;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  const DiffDriveGeometry geometry{};
  MotionNoiseOptions noise;
  noise.slip_sigma = 0.02;
  noise.scale_sigma = white_scale_sigma;
  double nees_sum = 0.0;
  int samples = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const double b_left = kBiasSigma * normal(rng), b_right = kBiasSigma * normal(rng);
    Pose2 truth = Pose2::Zero();
    JointPoseEkf ekf({truth}, {Eigen::Matrix3d::Identity() * 1e-6}, consider_sigma);
    for (int step = 1; step <= kSteps; ++step) {
      const WheelOdometry u{0.16, step % 200 < 100 ? 0.16 : 0.18};  // straight, then arcs
      truth = testing::DriveOnScaledTerrain(truth, u, Eigen::Vector2d(b_left, b_right), 0.02,
                                            geometry, normal, rng);
      ekf.Predict(0, PredictMotion(ekf.pose(0), u, geometry, noise));
      std::vector<JointObservation> observations = {
          {JointObservation::Kind::kHeading, 0, -1,
           Eigen::VectorXd::Constant(1, truth[kTheta] + 0.02 * normal(rng)),
           Eigen::MatrixXd::Constant(1, 1, 4e-4)}};
      if (step % 100 == 0) {
        observations.push_back({JointObservation::Kind::kPositionFix, 0, -1,
                                Eigen::Vector2d(truth[kX] + 0.02 * normal(rng),
                                                truth[kY] + 0.02 * normal(rng)),
                                Eigen::Matrix2d::Identity() * 4e-4});
      }
      ekf.Correct(observations, 1.0);
      if (step % 10 == 0) {
        Eigen::Vector3d e = ekf.pose(0) - truth;
        e[kTheta] = std::remainder(e[kTheta], 2.0 * 3.141592653589793);
        nees_sum += e.dot(ekf.covariance(0).ldlt().solve(e));
        ++samples;
      }
    }
  }
  return nees_sum / samples;
}

TEST(JointPoseEkf, ConsiderStatesCoverAWheelScaleBias) {
  EXPECT_GT(MeanNeesOverTrials(0.0, 0.0), 10.0);  // slip-only Q: the bias is invisible
  const double consider = MeanNeesOverTrials(0.0125, 0.0);
  EXPECT_GT(consider, 2.5);
  EXPECT_LT(consider, 3.5);
}

TEST(JointPoseEkf, ConsiderStatesAreNotEstimated) {
  const Pose2 start = Pose2::Zero();
  JointPoseEkf ekf({start}, {Eigen::Matrix3d::Identity() * 1e-4}, 0.0125);
  const MotionPrediction prediction =
      PredictMotion(start, {10.0, 10.0}, DiffDriveGeometry{}, MotionNoiseOptions{});
  ekf.Predict(0, prediction);
  // The bias made the pose uncertain along the travel, beyond the slip noise alone.
  EXPECT_GT(ekf.covariance(0)(kX, kX), prediction.Q(kX, kX) + 1e-4 + 1e-6);
  const JointObservation fix{JointObservation::Kind::kPositionFix, 0, -1,
                             Eigen::Vector2d(prediction.mean[kX] - 0.02, 0.0),
                             Eigen::Matrix2d::Identity() * 1e-6};
  EXPECT_EQ(ekf.Correct(std::span<const JointObservation>(&fix, 1), 1.0).fused, 1);
  EXPECT_NEAR(ekf.pose(0)[kX], prediction.mean[kX] - 0.02, 1e-3);
  EXPECT_EQ(ekf.size(), 1);
}

// Two robots 2 m apart on terrain with known, different wheel-scale errors, each with its
// heading every step and a position fix every 125 steps (staggered), and robot 0 ranging
// robot 1 every 25 steps. Returns the robots' final wheel_scale() and the position RMS.
struct JointScaleRun {
  std::vector<Eigen::Vector2d> b;
  double rms_position_m = 0.0;
};

const std::vector<Eigen::Vector2d> kTrueScales = {Eigen::Vector2d(-0.015, -0.01),
                                                  Eigen::Vector2d(0.012, -0.006)};

JointScaleRun DriveTwoOnScaledWheels(WheelScaleStates states) {
  constexpr int kSteps = 3750;  // 2 min of 32 ms
  constexpr double kSlip = 0.01;
  std::mt19937_64 rng(17);
  std::normal_distribution<double> normal(0.0, 1.0);
  const DiffDriveGeometry geometry{};
  MotionNoiseOptions noise;
  noise.slip_sigma = kSlip;
  noise.scale_sigma = 0.0;
  std::vector<Pose2> truth = {Pose2(0.0, 0.0, 0.0), Pose2(0.0, 2.0, 0.0)};
  JointPoseEkf ekf(truth, {Eigen::Matrix3d::Identity() * 1e-6, Eigen::Matrix3d::Identity() * 1e-6},
                   0.0125, states);
  double squared_error_sum = 0.0;
  int samples = 0;
  for (int step = 1; step <= kSteps; ++step) {
    // Both drive straight, then arc the same way (left, later right): they stay apart.
    const int phase = step / 125 % 4;
    const WheelOdometry u = phase == 1   ? WheelOdometry{0.14, 0.18}
                            : phase == 3 ? WheelOdometry{0.18, 0.14}
                                         : WheelOdometry{0.16, 0.16};
    std::vector<JointObservation> observations;
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector2d& b = kTrueScales[static_cast<size_t>(i)];
      truth[static_cast<size_t>(i)] = testing::DriveOnScaledTerrain(
          truth[static_cast<size_t>(i)], u, b, kSlip, geometry, normal, rng);
      ekf.Predict(i, PredictMotion(ekf.pose(i), u, geometry, noise, ekf.wheel_scale(i)));
      const Pose2& t = truth[static_cast<size_t>(i)];
      observations.push_back(
          {JointObservation::Kind::kHeading, i, -1,
           Eigen::VectorXd::Constant(1, WrapAngle(t[kTheta] + 0.02 * normal(rng))),
           Eigen::MatrixXd::Constant(1, 1, 4e-4)});
      if ((step + 60 * i) % 125 == 0) {
        observations.push_back({JointObservation::Kind::kPositionFix, i, -1,
                                t.head<2>() + 0.01 * Eigen::Vector2d(normal(rng), normal(rng)),
                                Eigen::Matrix2d::Identity() * 1e-4});
      }
    }
    if (step % 25 == 0) {
      Eigen::Vector2d z = LinearizeRangeBearing(truth[0], truth[1]).predicted +
                          Eigen::Vector2d(0.02 * normal(rng), 0.01 * normal(rng));
      z[1] = WrapAngle(z[1]);
      observations.push_back({JointObservation::Kind::kRangeBearing, 0, 1, z,
                              Eigen::Vector2d(4e-4, 1e-4).asDiagonal()});
    }
    EXPECT_EQ(ekf.Correct(observations, 1.0).fused, static_cast<int>(observations.size()));
    if (step > 1250) {
      for (int i = 0; i < 2; ++i) {
        squared_error_sum += (ekf.pose(i) - truth[static_cast<size_t>(i)]).head<2>().squaredNorm();
        ++samples;
      }
    }
  }
  JointScaleRun run;
  for (int i = 0; i < 2; ++i) run.b.push_back(ekf.wheel_scale(i));
  run.rms_position_m = std::sqrt(squared_error_sum / samples);
  return run;
}

TEST(JointPoseEkf, EstimatedWheelScaleStatesLearnEachRobotsTerrain) {
  const JointScaleRun estimate = DriveTwoOnScaledWheels(WheelScaleStates::kEstimate);
  const JointScaleRun consider = DriveTwoOnScaledWheels(WheelScaleStates::kConsider);
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2d error =
        estimate.b[static_cast<size_t>(i)] - kTrueScales[static_cast<size_t>(i)];
    std::printf("robot %d: b (%.5f, %.5f), error (%.5f, %.5f)\n", i,
                estimate.b[static_cast<size_t>(i)][0], estimate.b[static_cast<size_t>(i)][1],
                error[0], error[1]);
    EXPECT_LT(error.cwiseAbs().maxCoeff(), 0.002) << "robot " << i;
    EXPECT_EQ(consider.b[static_cast<size_t>(i)], Eigen::Vector2d::Zero()) << "robot " << i;
  }
  std::printf("position RMS: estimate %.4f m, consider %.4f m\n", estimate.rms_position_m,
              consider.rms_position_m);
  EXPECT_LT(estimate.rms_position_m, 0.7 * consider.rms_position_m);
}

}  // namespace
}  // namespace swarm::estimation
