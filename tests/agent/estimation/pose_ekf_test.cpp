#include "agent/core/estimation/pose_ekf.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "agent/core/estimation/range_bearing.h"
#include "common/geometry/angle.h"
#include "tests/agent/estimation/monte_carlo.h"
#include "tests/agent/estimation/scaled_terrain.h"

namespace swarm::estimation {
namespace {

const Eigen::Matrix3d kP0 = 0.1 * Eigen::Matrix3d::Identity();  // the paper's initial P

double MinEigenvalue(const Eigen::Matrix3d& P) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P).eigenvalues().minCoeff();
}

TEST(PoseEkf, PredictGrowsCovarianceWithMotionNotAtRest) {
  const DiffDriveGeometry geometry;
  const MotionNoiseOptions noise;
  PoseEkf moving(Pose2::Zero(), 1e-4 * Eigen::Matrix3d::Identity());
  PoseEkf resting(Pose2::Zero(), 1e-4 * Eigen::Matrix3d::Identity());
  for (int step = 0; step < 100; ++step) {
    moving.Predict(PredictMotion(moving.state(), {0.15, 0.16}, geometry, noise));
    resting.Predict(PredictMotion(resting.state(), {0.0, 0.0}, geometry, noise));
  }
  EXPECT_GT(moving.covariance().trace(), 2.0 * 3e-4);
  EXPECT_NEAR(resting.covariance().trace(), 3e-4, 1e-6);  // only the variance floor
  EXPECT_TRUE(resting.state().isZero());
}

TEST(PoseEkf, ZeroMeasurementsIsANoOp) {
  PoseEkf ekf(Pose2(1.0, 2.0, 0.3), kP0);
  const CorrectionReport report = ekf.Correct({});
  EXPECT_EQ(report.fused, 0);
  EXPECT_EQ(report.gated, 0);
  EXPECT_EQ(report.rejected_invalid, 0);
  EXPECT_EQ(report.nis, 0.0);
  EXPECT_EQ(ekf.state(), Pose2(1.0, 2.0, 0.3));
  EXPECT_EQ(ekf.covariance(), kP0);
}

TEST(PoseEkf, HeadingUpdateWrapsAcrossPi) {
  PoseEkf ekf(Pose2(0.0, 0.0, 3.1), kP0);
  const Measurement imu = MakeHeadingMeasurement(-3.1, 0.02);
  const CorrectionReport report = ekf.Correct(std::span(&imu, 1));
  ASSERT_EQ(report.fused, 1);
  // The two headings are 0.083 rad apart across the cut; the estimate must move across it
  // towards -3.1, not swing back through 0.
  const double true_gap = WrapAngle(-3.1 - 3.1);
  EXPECT_NEAR(true_gap, 2 * std::numbers::pi - 6.2, 1e-12);
  EXPECT_LT(std::abs(WrapAngle(ekf.state()[kTheta] - (-3.1))), 0.01);
  EXPECT_GT(std::abs(ekf.state()[kTheta]), 3.0);
  EXPECT_LT(report.nis, 1.0);
}

TEST(PoseEkf, FullPoseFixCollapsesCovariance) {
  PoseEkf ekf(Pose2(0.5, -0.2, 0.1), kP0);
  const Measurement fix =
      MakePoseFix(Pose2(0.52, -0.21, 0.09), 0.02 * 0.02 * Eigen::Matrix3d::Identity(), "peer_fix");
  const double before = ekf.covariance().trace();
  ASSERT_EQ(ekf.Correct(std::span(&fix, 1)).fused, 1);
  EXPECT_LT(ekf.covariance().trace(), before / 100.0);
  EXPECT_LT((ekf.state() - Pose2(0.52, -0.21, 0.09)).norm(), 1e-3);
}

TEST(PoseEkf, StackedIndependentFixesEqualSequentialUpdates) {
  const Pose2 x0(1.0, 1.0, 0.5);
  Eigen::Matrix3d P0;
  P0 << 0.2, 0.05, 0.01,  //
      0.05, 0.3, -0.02,   //
      0.01, -0.02, 0.1;
  std::vector<Measurement> fixes;
  Eigen::Matrix2d R1;
  R1 << 0.04, 0.01, 0.01, 0.09;
  fixes.push_back(MakePositionFix(Eigen::Vector2d(1.2, 0.9), R1, "peer:1"));
  fixes.push_back(
      MakePositionFix(Eigen::Vector2d(0.9, 1.1), 0.02 * Eigen::Matrix2d::Identity(), "peer:2"));
  fixes.push_back(MakePositionFix(Eigen::Vector2d(1.05, 1.05), 0.5 * R1, "peer:3"));
  for (Measurement& fix : fixes) fix.gate = false;

  // Linear H, independent R: one stacked update is algebraically the sequential ones.
  PoseEkf stacked(x0, P0);
  const CorrectionReport report = stacked.Correct(fixes);
  EXPECT_EQ(report.fused, 3);
  EXPECT_GT(report.nis, 0.0);

  PoseEkf sequential(x0, P0);
  for (const Measurement& fix : fixes) ASSERT_EQ(sequential.Correct(std::span(&fix, 1)).fused, 1);

  EXPECT_LT((stacked.state() - sequential.state()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((stacked.covariance() - sequential.covariance()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(PoseEkf, OutlierIsGatedAndCounted) {
  PoseEkf ekf(Pose2::Zero(), 0.01 * Eigen::Matrix3d::Identity());
  std::vector<Measurement> batch;
  batch.push_back(
      MakePositionFix(Eigen::Vector2d(0.05, 0.0), 0.01 * Eigen::Matrix2d::Identity(), "peer:1"));
  batch.push_back(
      MakePositionFix(Eigen::Vector2d(3.0, -2.0), 0.01 * Eigen::Matrix2d::Identity(), "peer:2"));
  const CorrectionReport report = ekf.Correct(batch);
  EXPECT_EQ(report.fused, 1);
  EXPECT_EQ(report.gated, 1);
  EXPECT_EQ(report.rejected_invalid, 0);
  EXPECT_LT(ekf.state().head<2>().norm(), 0.05);

  // The same outlier passes when its gate is switched off.
  batch[1].gate = false;
  PoseEkf ungated(Pose2::Zero(), 0.01 * Eigen::Matrix3d::Identity());
  EXPECT_EQ(ungated.Correct(batch).fused, 2);
}

TEST(PoseEkf, InvalidMeasurementsAreRejectedAndCounted) {
  PoseEkf ekf(Pose2(1.0, 2.0, 0.3), kP0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Measurement> batch;
  batch.push_back(
      MakePositionFix(Eigen::Vector2d(nan, 2.0), 0.01 * Eigen::Matrix2d::Identity(), "nan_z"));
  batch.push_back(MakeHeadingMeasurement(0.3, nan));  // NaN in R
  Eigen::Matrix2d indefinite;
  indefinite << 0.01, 0.0, 0.0, -0.01;
  batch.push_back(MakePositionFix(Eigen::Vector2d(1.0, 2.0), indefinite, "bad_r"));
  Eigen::Matrix2d asymmetric;
  asymmetric << 0.01, 0.005, 0.0, 0.01;
  batch.push_back(MakePositionFix(Eigen::Vector2d(1.0, 2.0), asymmetric, "asymmetric_r"));
  Measurement wrong_size = MakeHeadingMeasurement(0.3, 0.02);
  wrong_size.R = Eigen::MatrixXd::Identity(2, 2);
  batch.push_back(wrong_size);
  Measurement bad_angular_row = MakeHeadingMeasurement(0.3, 0.02);
  bad_angular_row.angular_rows = {1};
  batch.push_back(bad_angular_row);
  Measurement no_model = MakeHeadingMeasurement(0.3, 0.02);
  no_model.model = nullptr;
  batch.push_back(no_model);
  Measurement nan_model = MakeHeadingMeasurement(0.3, 0.02);
  nan_model.model = [nan](const Pose2&) {
    return Linearization{Eigen::VectorXd::Constant(1, nan), Eigen::MatrixXd::Zero(1, 3)};
  };
  batch.push_back(nan_model);
  batch.push_back(MakeHeadingMeasurement(0.31, 0.02));  // the one good reading

  const CorrectionReport report = ekf.Correct(batch);
  EXPECT_EQ(report.rejected_invalid, 8);
  EXPECT_EQ(report.fused, 1);
  EXPECT_TRUE(ekf.state().allFinite());
  EXPECT_TRUE(ekf.covariance().allFinite());
  EXPECT_GT(MinEigenvalue(ekf.covariance()), 0.0);
}

TEST(PoseEkf, JosephFormKeepsCovarianceSymmetricPositiveDefinite) {
  std::mt19937 rng(20240531);  // fixed seed: the test must be reproducible
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> wheel(-0.6, 0.6);
  const DiffDriveGeometry geometry;
  MotionNoiseOptions noise;
  noise.scale_sigma = 0.01;
  PoseEkf ekf(Pose2::Zero(), kP0);
  Pose2 truth = Pose2::Zero();

  for (int cycle = 0; cycle < 5000; ++cycle) {
    const WheelOdometry u{wheel(rng), wheel(rng)};
    truth = IntegrateDiffDrive(truth, u.left_rad * geometry.wheel_radius_m,
                               u.right_rad * geometry.wheel_radius_m, geometry.wheel_base_m);
    ekf.Predict(PredictMotion(ekf.state(), u, geometry, noise));

    std::vector<Measurement> batch;
    batch.push_back(MakeHeadingMeasurement(WrapAngle(truth[kTheta] + 0.02 * normal(rng)), 0.02));
    if (cycle % 7 == 0) {
      // Very precise fixes are the hard case for (I - K H) P: they cancel almost all of P.
      const double sigma = cycle % 2 == 0 ? 1e-4 : 0.02;
      batch.push_back(
          MakePoseFix(Pose2(truth[kX] + sigma * normal(rng), truth[kY] + sigma * normal(rng),
                            WrapAngle(truth[kTheta] + sigma * normal(rng))),
                      sigma * sigma * Eigen::Matrix3d::Identity(), "fix"));
    }
    if (cycle % 3 == 0) {
      batch.push_back(
          MakePositionFix(truth.head<2>() + Eigen::Vector2d(normal(rng), normal(rng)) * 0.05,
                          0.05 * 0.05 * Eigen::Matrix2d::Identity(), "peer:1"));
    }
    ekf.Correct(batch);

    const Eigen::Matrix3d& P = ekf.covariance();
    ASSERT_TRUE(P.allFinite()) << "cycle " << cycle;
    ASSERT_EQ(P, P.transpose()) << "cycle " << cycle;
    ASSERT_GT(MinEigenvalue(P), 0.0) << "cycle " << cycle;
  }
  EXPECT_LT((ekf.state() - truth).head<2>().norm(), 0.5);
}

TEST(PoseEkf, ResetReplacesStateAndCovariance) {
  PoseEkf ekf(Pose2::Zero(), kP0);
  ekf.Reset(Pose2(1.0, 2.0, 4.0), 0.5 * Eigen::Matrix3d::Identity());
  EXPECT_NEAR(ekf.state()[kTheta], 4.0 - 2 * std::numbers::pi, 1e-12);
  EXPECT_EQ(ekf.covariance(), 0.5 * Eigen::Matrix3d::Identity());
}

// --- Wheel-scale consider states -------------------------------------------------------------

constexpr double kScaleSigma = 0.0125;

// The augmented covariance propagated by the 5x5 model [pose; b] -> [F B; 0 I] [pose; b].
AugmentedCovariance PropagateAugmented(const AugmentedCovariance& P,
                                       const MotionPrediction& prediction) {
  AugmentedCovariance F = AugmentedCovariance::Identity();
  F.topLeftCorner<3, 3>() = prediction.F;
  F.topRightCorner<3, 2>() = prediction.B;
  AugmentedCovariance Q = AugmentedCovariance::Zero();
  Q.topLeftCorner<3, 3>() = prediction.Q;
  return F * P * F.transpose() + Q;
}

TEST(PoseEkf, ConsiderPredictionIsTheAugmentedOne) {
  const DiffDriveGeometry geometry;
  MotionNoiseOptions noise;
  noise.scale_sigma = 0.0;
  PoseEkf ekf(Pose2(0.5, -1.0, 0.3), kP0 * 1e-2, kScaleSigma);
  AugmentedCovariance expected = ekf.augmented_covariance();
  const Eigen::Matrix2d scale_prior = expected.bottomRightCorner<2, 2>();
  EXPECT_TRUE(scale_prior.isApprox(Eigen::Matrix2d::Identity() * kScaleSigma * kScaleSigma));
  for (int step = 0; step < 50; ++step) {
    const WheelOdometry u{0.15, step < 25 ? 0.15 : 0.2};
    const MotionPrediction prediction = PredictMotion(ekf.state(), u, geometry, noise);
    expected = PropagateAugmented(expected, prediction);
    ekf.Predict(prediction);
  }
  EXPECT_LT((ekf.augmented_covariance() - expected).cwiseAbs().maxCoeff(), 1e-15);
  // The bias made x and y uncertain far beyond the slip noise.
  PoseEkf white(Pose2(0.5, -1.0, 0.3), kP0 * 1e-2);
  for (int step = 0; step < 50; ++step) {
    white.Predict(PredictMotion(white.state(), {0.15, step < 25 ? 0.15 : 0.2}, geometry, noise));
  }
  EXPECT_GT(ekf.covariance().trace(), white.covariance().trace() + 1e-6);
  EXPECT_TRUE(white.pose_scale_covariance().isZero());
  const AugmentedCovariance white_P = white.augmented_covariance();
  EXPECT_TRUE(white_P.rightCols<2>().isZero());
}

TEST(PoseEkf, ConsiderStatesAreNotUpdatedAndTheirCrossCovarianceIs) {
  const DiffDriveGeometry geometry;
  MotionNoiseOptions noise;
  noise.scale_sigma = 0.0;
  PoseEkf ekf(Pose2::Zero(), kP0 * 1e-3, kScaleSigma);
  for (int step = 0; step < 40; ++step) {
    ekf.Predict(PredictMotion(ekf.state(), {0.16, 0.17}, geometry, noise));
  }
  const AugmentedCovariance prior = ekf.augmented_covariance();

  // The stacked update, against the 5-state Joseph form with the b rows of K zeroed.
  const std::vector<Measurement> batch = {
      MakeHeadingMeasurement(ekf.state()[kTheta] + 0.01, 0.02),
      MakePositionFix(ekf.state().head<2>() + Eigen::Vector2d(0.02, -0.01),
                      Eigen::Matrix2d::Identity() * 1e-4, "fix")};
  Eigen::Matrix<double, 3, 5> H = Eigen::Matrix<double, 3, 5>::Zero();
  H(0, kTheta) = 1.0;
  H(1, kX) = 1.0;
  H(2, kY) = 1.0;
  const Eigen::Matrix3d R = Eigen::Vector3d(4e-4, 1e-4, 1e-4).asDiagonal();
  Eigen::Matrix<double, 5, 3> K =
      prior * H.transpose() * (H * prior * H.transpose() + R).inverse();
  K.bottomRows<2>().setZero();
  const AugmentedCovariance I_KH = AugmentedCovariance::Identity() - K * H;
  const AugmentedCovariance expected = I_KH * prior * I_KH.transpose() + K * R * K.transpose();
  ASSERT_EQ(ekf.Correct(batch, 1.0).fused, 2);
  const AugmentedCovariance posterior = ekf.augmented_covariance();
  EXPECT_LT((posterior - expected).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Matrix2d prior_scale = prior.bottomRightCorner<2, 2>();
  const Eigen::Matrix2d posterior_scale = posterior.bottomRightCorner<2, 2>();
  EXPECT_EQ(posterior_scale, prior_scale);
  const double prior_cross = prior.topRightCorner<3, 2>().norm();
  const double posterior_cross = posterior.topRightCorner<3, 2>().norm();
  EXPECT_LT(posterior_cross, prior_cross);

  // Split CI leaves them alone too, and the augmented covariance stays positive definite.
  PeerSightingInput sighting;
  sighting.range_bearing = Eigen::Vector2d(2.0, 0.05);
  sighting.sensor_covariance = Eigen::Vector2d(4e-4, 1e-4).asDiagonal();
  sighting.other_pose = Pose2(ekf.state()[kX] + 2.0, ekf.state()[kY], 0.0);
  sighting.other_covariance = Eigen::Matrix3d::Identity() * 1e-3;
  const Measurement peer = MakeDetectorSideMeasurement(sighting, ekf.state(), "we_saw_peer");
  ASSERT_EQ(ekf.CorrectBySplitCi(std::span(&peer, 1), 1.0).fused, 1);
  const Eigen::Matrix2d after_ci_scale = ekf.augmented_covariance().bottomRightCorner<2, 2>();
  EXPECT_EQ(after_ci_scale, prior_scale);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<AugmentedCovariance>(ekf.augmented_covariance())
                .eigenvalues()
                .minCoeff(),
            0.0);
}

TEST(PoseEkf, RestoreBringsBackTheWholeAugmentedState) {
  const DiffDriveGeometry geometry;
  PoseEkf ekf(Pose2::Zero(), kP0 * 1e-3, kScaleSigma);
  ekf.Predict(PredictMotion(ekf.state(), {3.0, 3.5}, geometry, MotionNoiseOptions{}));
  const Pose2 saved_x = ekf.state();
  const AugmentedCovariance saved_P = ekf.augmented_covariance();
  ekf.Predict(PredictMotion(ekf.state(), {3.0, 2.0}, geometry, MotionNoiseOptions{}));
  ekf.Restore(saved_x, saved_P);
  EXPECT_EQ(ekf.state(), saved_x);
  EXPECT_EQ(ekf.augmented_covariance(), saved_P);
}

// A robot drives on terrain whose wheels have a constant scale error drawn from the prior
// (the default terrain's 1.25 %), heading measured every step, a position fix every 125 steps
// (the paper's 4 s). Mean NEES of the pose at every 5th step over many trials.
double MeanNees(bool consider, double white_scale_sigma) {
  constexpr int kTrials = 200, kSteps = 750;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  const DiffDriveGeometry geometry;
  MotionNoiseOptions noise;
  noise.slip_sigma = 0.02;
  noise.scale_sigma = white_scale_sigma;
  double nees_sum = 0.0;
  int samples = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const double b_left = kScaleSigma * normal(rng), b_right = kScaleSigma * normal(rng);
    Pose2 truth = Pose2::Zero();
    PoseEkf ekf(truth, Eigen::Matrix3d::Identity() * 1e-6, consider ? kScaleSigma : 0.0);
    for (int step = 1; step <= kSteps; ++step) {
      const WheelOdometry u{0.16, step % 250 < 125 ? 0.16 : 0.18};  // straight, then arcs
      truth = testing::DriveOnScaledTerrain(truth, u, Eigen::Vector2d(b_left, b_right), 0.02,
                                            geometry, normal, rng);
      ekf.Predict(PredictMotion(ekf.state(), u, geometry, noise));
      std::vector<Measurement> batch = {
          MakeHeadingMeasurement(truth[kTheta] + 0.02 * normal(rng), 0.02)};
      if (step % 125 == 0) {
        batch.push_back(MakePositionFix(
            truth.head<2>() + 0.02 * Eigen::Vector2d(normal(rng), normal(rng)),
            Eigen::Matrix2d::Identity() * 4e-4, "fix"));
      }
      ekf.Correct(batch, 1.0);
      if (step % 5 == 0) {
        Eigen::Vector3d e = ekf.state() - truth;
        e[kTheta] = WrapAngle(e[kTheta]);
        nees_sum += e.dot(ekf.covariance().ldlt().solve(e));
        ++samples;
      }
    }
  }
  return nees_sum / samples;
}

TEST(PoseEkf, ConsiderStatesKeepNeesHonestUnderAWheelScaleBias) {
  const double consider = MeanNees(true, 0.0);
  const double white = MeanNees(false, 0.15);  // the agents' white stand-in, sized to 4 s
  const double slip_only = MeanNees(false, 0.0);
  std::printf("mean NEES (3 expected): consider %.2f, white %.2f, slip only %.2f\n", consider,
              white, slip_only);
  EXPECT_GT(consider, 2.5);
  EXPECT_LT(consider, 3.5);
  EXPECT_GT(slip_only, 10.0);
  EXPECT_TRUE(white < 2.5 || white > 3.5) << white;
}

// --- Estimated wheel-scale states --------------------------------------------------------------

// What a run with wheel-scale states ends with.
struct ScaleRun {
  Eigen::Vector2d b = Eigen::Vector2d::Zero();    // wheel_scale() at the end
  Eigen::Matrix2d P_b = Eigen::Matrix2d::Zero();  // augmented_covariance()'s bottom-right 2x2
  double rms_position_m = 0.0;                    // position RMS after the first minute
};

// The terrain's true wheel-scale errors: ground travel = encoder travel * (1 + b).
const Eigen::Vector2d kTrueScale(-0.015, -0.01);
constexpr double kSlipSigma = 0.01;  // the random part, per wheel and step
constexpr int kThreeMinutes = 5625;  // steps of 32 ms

// A robot on terrain with kTrueScale and random slip drives `path(step)` for `steps` steps,
// its heading measured every step, its position fixed every `fix_every` steps (0: never).
// Same seed, same truth and readings for every call, whatever `states`.
template <typename Path>
ScaleRun DriveOnScaledWheels(WheelScaleStates states, Path path, int steps, int fix_every) {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> normal(0.0, 1.0);
  const DiffDriveGeometry geometry;
  MotionNoiseOptions noise;
  noise.slip_sigma = kSlipSigma;
  noise.scale_sigma = 0.0;  // the states carry the bias
  Pose2 truth = Pose2::Zero();
  PoseEkf ekf(truth, Eigen::Matrix3d::Identity() * 1e-6, kScaleSigma, states);
  EXPECT_EQ(ekf.wheel_scale_states(), states);
  double squared_error_sum = 0.0;
  int samples = 0;
  for (int step = 1; step <= steps; ++step) {
    const WheelOdometry u = path(step);
    truth = testing::DriveOnScaledTerrain(truth, u, kTrueScale, kSlipSigma, geometry, normal, rng);
    ekf.Predict(PredictMotion(ekf.state(), u, geometry, noise, ekf.wheel_scale()));
    std::vector<Measurement> batch = {
        MakeHeadingMeasurement(WrapAngle(truth[kTheta] + 0.02 * normal(rng)), 0.02)};
    if (fix_every > 0 && step % fix_every == 0) {
      batch.push_back(
          MakePositionFix(truth.head<2>() + 0.01 * Eigen::Vector2d(normal(rng), normal(rng)),
                          Eigen::Matrix2d::Identity() * 1e-4, "fix"));
    }
    EXPECT_EQ(ekf.Correct(batch, 1.0).fused, static_cast<int>(batch.size()));
    if (step > 1875) {
      squared_error_sum += (ekf.state() - truth).head<2>().squaredNorm();
      ++samples;
    }
  }
  ScaleRun run;
  run.b = ekf.wheel_scale();
  run.P_b = ekf.augmented_covariance().bottomRightCorner<2, 2>();
  run.rms_position_m = std::sqrt(squared_error_sum / std::max(samples, 1));
  return run;
}

// Straight, a left arc, straight, a right arc: 4 s each.
WheelOdometry StraightAndArcs(int step) {
  switch (step / 125 % 4) {
    case 1:
      return {0.14, 0.18};
    case 3:
      return {0.18, 0.14};
    default:
      return {0.16, 0.16};
  }
}

// Straight for 4 s, then a turn on the spot for 2 s (alternately left and right).
WheelOdometry StraightAndSpins(int step) {
  const int phase = step % 375;
  if (phase < 250) return {0.16, 0.16};
  return step / 375 % 2 == 0 ? WheelOdometry{-0.08, 0.08} : WheelOdometry{0.08, -0.08};
}

TEST(PoseEkf, EstimatedWheelScaleLearnsTheTerrainFromHeadingAndFixes) {
  const ScaleRun estimate =
      DriveOnScaledWheels(WheelScaleStates::kEstimate, StraightAndArcs, kThreeMinutes, 125);
  const ScaleRun consider =
      DriveOnScaledWheels(WheelScaleStates::kConsider, StraightAndArcs, kThreeMinutes, 125);
  const Eigen::Vector2d error = estimate.b - kTrueScale;
  const Eigen::Vector2d sigma = estimate.P_b.diagonal().cwiseSqrt();
  std::printf(
      "estimated b (%.5f, %.5f), error (%.5f, %.5f), sigma (%.5f, %.5f); position RMS "
      "estimate %.4f m, consider %.4f m\n",
      estimate.b[0], estimate.b[1], error[0], error[1], sigma[0], sigma[1], estimate.rms_position_m,
      consider.rms_position_m);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(std::abs(error[i]), 3.0 * sigma[i]) << "wheel " << i;
    EXPECT_LT(std::abs(error[i]), 0.003) << "wheel " << i;
    EXPECT_LT(sigma[i], 0.25 * kScaleSigma) << "wheel " << i;  // learnt, not the prior
  }
  EXPECT_LT(estimate.rms_position_m, 0.7 * consider.rms_position_m);
  // Consider states never move and keep their prior, to the bit.
  EXPECT_EQ(consider.b, Eigen::Vector2d::Zero());
  EXPECT_EQ(consider.P_b, Eigen::Matrix2d::Identity() * kScaleSigma * kScaleSigma);
}

TEST(PoseEkf, HeadingAloneLearnsTheWheelScaleDifference) {
  const ScaleRun run =
      DriveOnScaledWheels(WheelScaleStates::kEstimate, StraightAndSpins, kThreeMinutes, 0);
  // d = b_right - b_left drives the heading on straights; the sum, the turns on the spot.
  const Eigen::Vector2d difference(-1.0, 1.0), sum(1.0, 1.0);
  const double d_error = difference.dot(run.b - kTrueScale);
  const double d_sigma = std::sqrt(difference.dot(run.P_b * difference));
  const double s_error = sum.dot(run.b - kTrueScale);
  const double s_sigma = std::sqrt(sum.dot(run.P_b * sum));
  const double prior_sigma = std::sqrt(2.0) * kScaleSigma;  // of either, before the run
  std::printf(
      "b_right - b_left %.5f (true %.5f), sigma %.5f; b_left + b_right error %.5f, "
      "sigma %.5f\n",
      difference.dot(run.b), difference.dot(kTrueScale), d_sigma, s_error, s_sigma);
  EXPECT_LT(std::abs(d_error), 3.0 * d_sigma);
  EXPECT_LT(std::abs(d_error), 0.001);
  EXPECT_LT(d_sigma, 0.05 * prior_sigma);
  EXPECT_LT(std::abs(s_error), 3.0 * s_sigma);
  EXPECT_LT(s_sigma, 0.25 * prior_sigma);
}

// A filter with estimated wheel-scale states and a cross-covariance with them.
PoseEkf DrivenEstimatingFilter() {
  const DiffDriveGeometry geometry;
  MotionNoiseOptions noise;
  noise.scale_sigma = 0.0;
  PoseEkf ekf(Pose2(0.0, 0.0, 0.2), Eigen::Vector3d(0.01, 0.01, 1e-4).asDiagonal(), kScaleSigma,
              WheelScaleStates::kEstimate);
  for (int step = 0; step < 40; ++step) {
    ekf.Predict(PredictMotion(ekf.state(), {0.16, 0.17}, geometry, noise, ekf.wheel_scale()));
  }
  return ekf;
}

TEST(PoseEkf, OneWeightPerStepWithOnePeerIsThePerMeasurementUpdate) {
  const PoseEkf prior = DrivenEstimatingFilter();
  PeerSightingInput sighting;
  sighting.other_pose = prior.state() + Pose2(2.0, 0.6, -1.0);
  sighting.range_bearing = LinearizeRangeBearing(prior.state(), sighting.other_pose).predicted +
                           Eigen::Vector2d(0.05, 0.02);
  sighting.sensor_covariance = Eigen::Vector2d(4e-4, 1e-4).asDiagonal();
  sighting.other_covariance = Eigen::Vector3d(0.004, 0.002, 1e-4).asDiagonal();
  const std::vector<Measurement> one = {
      MakeDetectorSideMeasurement(sighting, prior.state(), "we_saw_peer")};
  PoseEkf per_measurement = prior, per_step = prior;
  ASSERT_EQ(per_measurement.CorrectBySplitCi(one, 1.0).fused, 1);
  ASSERT_EQ(
      per_step.CorrectBySplitCi(one, 1.0, {.one_weight_per_step = true}).fused,
      1);
  EXPECT_LT((per_step.state() - per_measurement.state()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((per_step.augmented_covariance() - per_measurement.augmented_covariance())
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  EXPECT_LT((per_step.wheel_scale() - per_measurement.wheel_scale()).cwiseAbs().maxCoeff(), 1e-12);
  // The update did reach the scale states, through their cross-covariance with the pose.
  EXPECT_GT(per_step.wheel_scale().norm(), 1e-6);
  EXPECT_GT((per_step.state() - prior.state()).norm(), 1e-3);
}

// Two peers' estimates in one step, each correlated with ours in a way nobody tracks (each
// fused part of our estimate before), not with each other: our error e = u_a + u_b, split
// into independent halves, and peer i's error is 1.2 u_i plus its own. One split-CI update
// for both must cover the real error; the naive stacked update does not.
TEST(PoseEkf, OneWeightPerStepWithTwoPeersIsConsistent) {
  const Pose2 us_true(0.0, 0.0, 0.2), a_true(2.0, 0.6, -1.0), b_true(-0.8, 1.7, 0.5);
  const Eigen::Matrix3d P_us = Eigen::Vector3d(0.01, 0.01, 1e-4).asDiagonal();
  const Eigen::Matrix2d R_sensor = Eigen::Vector2d(4e-4, 1e-4).asDiagonal();
  const Eigen::Matrix3d own = Eigen::Vector3d(1e-3, 1e-3, 1e-5).asDiagonal();
  const Eigen::Matrix3d P_peer = 1.44 * 0.5 * P_us + own;
  const Eigen::Matrix3d L_half = (0.5 * P_us).llt().matrixL();
  const Eigen::Matrix3d L_own = own.llt().matrixL();
  const Eigen::Matrix2d L_sensor = R_sensor.llt().matrixL();
  testing::NormalDraws draw(29);
  const auto sighting = [&](const Pose2& target, const Pose2& peer_estimate) {
    PeerSightingInput input{LinearizeRangeBearing(us_true, target).predicted + L_sensor * draw(2),
                            R_sensor, peer_estimate, P_peer};
    input.range_bearing[1] = WrapAngle(input.range_bearing[1]);
    return input;
  };
  constexpr int kTrials = 2000;
  double one_weight_sum = 0.0, naive_sum = 0.0, max_trace_ratio = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Vector3d u_a = L_half * draw(3), u_b = L_half * draw(3);
    const Pose2 us = us_true + u_a + u_b;
    const Pose2 a = a_true + 1.2 * u_a + L_own * draw(3);
    const Pose2 b = b_true + 1.2 * u_b + L_own * draw(3);
    const std::vector<Measurement> two = {
        MakeDetectorSideMeasurement(sighting(a_true, a), us, "we_saw_a"),
        MakeDetectorSideMeasurement(sighting(b_true, b), us, "we_saw_b")};
    PoseEkf one_weight(us, P_us), naive(us, P_us);
    ASSERT_EQ(one_weight.CorrectBySplitCi(two, 1.0, {.one_weight_per_step = true})
                  .fused,
              2);
    ASSERT_EQ(naive.Correct(two, 1.0).fused, 2);
    // No larger than the prior in what CI minimises, the trace. (Not in every direction: the
    // heading, small in the trace, can come out wider, as with one weight per measurement.)
    max_trace_ratio = std::max(max_trace_ratio, one_weight.covariance().trace() / P_us.trace());
    one_weight_sum += testing::PoseNees(one_weight, us_true);
    naive_sum += testing::PoseNees(naive, us_true);
  }
  // The mean of kTrials 3-dof NEES samples of an honest filter stays below 3 + 2.33 sqrt(6 / N)
  // (the 99 % quantile of chi-square(3 N) / N) = 3.13.
  const double bound = 3.0 + 2.33 * std::sqrt(6.0 / kTrials);
  std::printf(
      "mean NEES: one weight per step %.3f, naive %.3f (bound %.3f); trace(P) / trace(P_prior) "
      "at most %.3f\n",
      one_weight_sum / kTrials, naive_sum / kTrials, bound, max_trace_ratio);
  EXPECT_LT(max_trace_ratio, 1.0);
  EXPECT_LT(one_weight_sum / kTrials, bound);
  EXPECT_GT(naive_sum / kTrials, 3.5);
}

// A fix whose shared part is the whole correlated error R_s = 0.01 I, plus sensor noise.
Measurement CorrelatedFix(const Eigen::Vector2d& xy, double shared_variance) {
  Measurement m = MakePositionFix(xy, Eigen::Matrix2d::Identity() * (shared_variance + 0.0025),
                                  "peer");
  m.R_shared = Eigen::Matrix2d::Identity() * shared_variance;
  return m;
}

TEST(PoseEkf, CorrelationBoundZeroIsTheNaiveUpdate) {
  const PoseEkf prior = DrivenEstimatingFilter();
  const std::vector<Measurement> one = {
      CorrelatedFix(prior.state().head<2>() + Eigen::Vector2d(0.04, -0.03), 0.01)};
  PoseEkf naive = prior, bounded = prior;
  ASSERT_EQ(naive.Correct(one, 1.0).fused, 1);
  ASSERT_EQ(bounded.CorrectBySplitCi(one, 1.0, {.correlation_bound = 0.0}).fused,
            1);
  EXPECT_LT((bounded.state() - naive.state()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((bounded.augmented_covariance() - naive.augmented_covariance()).cwiseAbs().maxCoeff(),
            1e-12);
  EXPECT_LT((bounded.wheel_scale() - naive.wheel_scale()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PoseEkf, CorrelationBoundOutsideZeroOneIsRejected) {
  const PoseEkf prior = DrivenEstimatingFilter();
  const std::vector<Measurement> one = {CorrelatedFix(prior.state().head<2>(), 0.01)};
  for (const double rho : {-0.1, 1.5, std::nan("")}) {
    PoseEkf ekf = prior;
    const CorrectionReport report =
        ekf.CorrectBySplitCi(one, 1.0, {.correlation_bound = rho});
    EXPECT_EQ(report.rejected_invalid, 1) << rho;
    EXPECT_EQ(report.fused, 0) << rho;
    EXPECT_TRUE(ekf.augmented_covariance().isApprox(prior.augmented_covariance())) << rho;
  }
}

// Our error and the fix's shared error correlated with coefficient exactly 0.4 in every
// direction (e_s = 0.4 L_s L^-1 e + sqrt(1 - 0.16) L_s w). A bound of 0.4 is honest and
// tighter than CI; bound 0, the naive update, is overconfident.
TEST(PoseEkf, CorrelationBoundThatHoldsIsConsistentAndTighterThanCi) {
  constexpr double kRho = 0.4, kShared = 0.01;
  const Pose2 truth(1.0, -2.0, 0.3);
  const Eigen::Matrix3d P = Eigen::Vector3d(0.01, 0.02, 1e-4).asDiagonal();
  const Eigen::Matrix3d L = P.llt().matrixL();
  const double L_s = std::sqrt(kShared), L_i = 0.05;
  testing::NormalDraws draw(41);
  constexpr int kTrials = 4000;
  double ci_sum = 0.0, bounded_sum = 0.0, naive_sum = 0.0, ci_trace = 0.0, bounded_trace = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Vector3d w = draw(3);
    const Eigen::Vector3d e = L * w;  // w = L^-1 e
    const Eigen::Vector2d e_shared =
        L_s * (kRho * w.head<2>() + std::sqrt(1.0 - kRho * kRho) * draw(2));
    const std::vector<Measurement> fix = {
        CorrelatedFix(truth.head<2>() + e_shared + L_i * draw(2), kShared)};
    PoseEkf ci(truth + e, P), bounded(truth + e, P), naive(truth + e, P);
    ASSERT_EQ(ci.CorrectBySplitCi(fix, 1.0).fused, 1);
    ASSERT_EQ(bounded.CorrectBySplitCi(fix, 1.0, {.correlation_bound = kRho})
                  .fused,
              1);
    ASSERT_EQ(naive.Correct(fix, 1.0).fused, 1);
    ci_sum += testing::PoseNees(ci, truth);
    bounded_sum += testing::PoseNees(bounded, truth);
    naive_sum += testing::PoseNees(naive, truth);
    ci_trace += ci.covariance().trace();
    bounded_trace += bounded.covariance().trace();
  }
  // 99 % quantile of chi-square(3 N) / N, the mean NEES of an honest filter.
  const double upper = 3.0 + 2.33 * std::sqrt(6.0 / kTrials);
  std::printf("mean NEES: ci %.3f, bound %.1f %.3f, naive %.3f (upper %.3f)\n", ci_sum / kTrials,
              kRho, bounded_sum / kTrials, naive_sum / kTrials, upper);
  EXPECT_LT(bounded_sum / kTrials, upper);
  EXPECT_GT(bounded_sum / kTrials, ci_sum / kTrials);
  EXPECT_LT(bounded_trace, ci_trace);
  EXPECT_GT(naive_sum / kTrials, upper);
}

// A split that is not one (NaN, or larger than R) and a shared source with a malformed
// Jacobian are refused in every CI grouping. (The plain update takes all of R as independent
// and ignores both.)
TEST(PoseEkf, MalformedSharedPartsAreRejectedNotFused) {
  const PoseEkf prior = DrivenEstimatingFilter();
  Measurement nan_split = CorrelatedFix(prior.state().head<2>(), 0.01);
  nan_split.R_shared(0, 0) = std::nan("");
  Measurement too_large = CorrelatedFix(prior.state().head<2>(), 0.01);
  too_large.R_shared = too_large.R * 2.0;
  PeerSightingInput sighting;
  sighting.other_pose = prior.state() + Pose2(2.0, 0.6, -1.0);
  sighting.range_bearing = LinearizeRangeBearing(prior.state(), sighting.other_pose).predicted;
  sighting.sensor_covariance = Eigen::Vector2d(4e-4, 1e-4).asDiagonal();
  sighting.other_covariance = Eigen::Vector3d(0.004, 0.002, 1e-4).asDiagonal();
  Measurement wrong_jacobian = MakeDetectorSideMeasurement(sighting, prior.state(), "peer");
  ASSERT_TRUE(wrong_jacobian.shared_source.has_value());
  wrong_jacobian.shared_source->jacobian = Eigen::MatrixXd::Ones(3, 2);
  const std::vector<Measurement> bad = {nan_split, too_large, wrong_jacobian};

  for (const CiOptions options :
       {CiOptions{}, CiOptions{.joint_per_source = true}, CiOptions{.one_weight_per_step = true}}) {
    PoseEkf ci = prior;
    const CorrectionReport report = ci.CorrectBySplitCi(bad, 1.0, options);
    EXPECT_EQ(report.rejected_invalid, 3);
    EXPECT_EQ(report.fused, 0);
    EXPECT_TRUE(ci.augmented_covariance().isApprox(prior.augmented_covariance()));
  }
}


// --- Split CI with all of R shared: covariance intersection of two estimates -----------------

// A pose fix whose error may be correlated with ours in any way: all of R is shared.
Measurement EchoFix(const Pose2& z, const Eigen::Matrix3d& R) {
  Measurement m = MakePoseFix(z, R, "echo");
  m.R_shared = m.R;
  m.gate = false;
  return m;
}

// The gain split CI applies to a fix with covariance R from a prior with covariance P: omega
// depends on P and R alone and the update is linear in (x, z), so column j of K is the step
// from x = 0 towards z = s e_j, over s.
Eigen::Matrix3d SplitCiGain(const Eigen::Matrix3d& P, const Eigen::Matrix3d& R) {
  constexpr double kStep = 1e-2;
  Eigen::Matrix3d K;
  for (int j = 0; j < 3; ++j) {
    PoseEkf ekf(Pose2::Zero(), P);
    const Measurement m = EchoFix(kStep * Pose2::Unit(j), R);
    EXPECT_EQ(ekf.CorrectBySplitCi(std::span(&m, 1), 1.0).fused, 1);
    K.col(j) = ekf.state() / kStep;
  }
  return K;
}

// Our error and the fix's come from the same noise w ~ N(0, I): e = L_a w, e_fix = L_b w.
// The fused estimate's error (I - K) e + K e_fix then has covariance M M^T with
// M = (I - K) L_a + K L_b, which the filter's P must cover.
TEST(PoseEkf, SplitCiWithAllOfRSharedCoversAnyFullCorrelation) {
  std::srand(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d L_a = Eigen::Matrix3d::Random() + 2.0 * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d L_b = Eigen::Matrix3d::Random() + 2.0 * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d A = 0.01 * L_a * L_a.transpose();
    const Eigen::Matrix3d B = 0.01 * L_b * L_b.transpose();
    PoseEkf ekf(Pose2(0.1, -0.2, 0.3), A);
    const Measurement m = EchoFix(Pose2(0.15, -0.1, 0.25), B);
    ASSERT_EQ(ekf.CorrectBySplitCi(std::span(&m, 1), 1.0).fused, 1) << "trial " << trial;
    const Eigen::Matrix3d K = SplitCiGain(A, B);
    const Eigen::Matrix3d M = (Eigen::Matrix3d::Identity() - K) * 0.1 * L_a + K * 0.1 * L_b;
    EXPECT_GE(MinEigenvalue(ekf.covariance() - M * M.transpose()), -1e-9) << "trial " << trial;
    // Never clearly worse than the better input (omega stops 1e-4 short of the ends).
    EXPECT_LE(ekf.covariance().trace(), std::min(A.trace(), B.trace()) * (1.0 + 1e-3))
        << "trial " << trial;
  }
}

// Mirror-image estimates, diag(1, 4) and diag(4, 1) in (x, y), with a heading so certain that it
// barely enters the trace: omega 1/2, P = (0.5 A^-1 + 0.5 B^-1)^-1 = 1.6 I, and the mean
// midway in information, (0.8, 0.8). Naive fusion would claim 0.8 I.
TEST(PoseEkf, SplitCiOfMirrorEstimatesWeighsThemEqually) {
  const Eigen::Matrix3d A = Eigen::Vector3d(1.0, 4.0, 1e-8).asDiagonal();
  PoseEkf ekf(Pose2(1.0, 0.0, 0.0), A);
  Measurement m = MakePositionFix(Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(4.0, 1.0).asDiagonal(),
                                  "mirror");
  m.R_shared = m.R;
  m.gate = false;
  ASSERT_EQ(ekf.CorrectBySplitCi(std::span(&m, 1), 1.0).fused, 1);
  const Eigen::Matrix2d P_xy = ekf.covariance().topLeftCorner<2, 2>();
  EXPECT_LT((P_xy - 1.6 * Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT((ekf.state().head<2>() - Eigen::Vector2d(0.8, 0.8)).cwiseAbs().maxCoeff(), 2e-3);
}

// A fix 10^4 times less certain than us: CI keeps (nearly) our estimate and covariance.
TEST(PoseEkf, SplitCiWithADominantPriorKeepsIt) {
  const Eigen::Matrix3d A = 0.01 * Eigen::Matrix3d::Identity();
  PoseEkf ekf(Pose2(1.0, 1.0, 0.0), A);
  const Measurement m = EchoFix(Pose2(5.0, 5.0, 0.0), 100.0 * Eigen::Matrix3d::Identity());
  ASSERT_EQ(ekf.CorrectBySplitCi(std::span(&m, 1), 1.0).fused, 1);
  EXPECT_LE(ekf.covariance().trace(), A.trace() * (1.0 + 1e-3));
  EXPECT_LT((ekf.state() - Pose2(1.0, 1.0, 0.0)).norm(), 1e-3);
}

}  // namespace
}  // namespace swarm::estimation
