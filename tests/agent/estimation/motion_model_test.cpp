#include "agent/core/estimation/motion_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include <numbers>

#include "common/geometry/angle.h"

namespace swarm::estimation {
namespace {

const DiffDriveGeometry kGeometry{};

Pose2 MeanAfter(const Pose2& x, double left_m, double right_m) {
  const WheelOdometry u{left_m / kGeometry.wheel_radius_m, right_m / kGeometry.wheel_radius_m};
  return PredictMotion(x, u, kGeometry, MotionNoiseOptions{}).mean;
}

Eigen::Vector3d Difference(const Pose2& a, const Pose2& b) {
  Eigen::Vector3d d = a - b;
  d[kTheta] = WrapAngle(d[kTheta]);
  return d;
}

struct Case {
  Pose2 x;
  double left_m;
  double right_m;
};

// Straight, gentle arc, sharp arc, spin in place, reverse, across the +-pi cut.
const Case kCases[] = {
    {Pose2(0.0, 0.0, 0.0), 0.015, 0.015},  {Pose2(1.0, -2.0, 0.7), 0.014, 0.016},
    {Pose2(-3.0, 0.5, -2.0), 0.005, 0.03}, {Pose2(0.2, 0.3, 1.2), -0.01, 0.01},
    {Pose2(0.0, 1.0, 2.5), -0.02, -0.012}, {Pose2(4.0, 4.0, 3.1), 0.3, 0.5},
};

TEST(PredictMotion, JacobiansMatchFiniteDifferences) {
  constexpr double kStep = 1e-5;
  for (const Case& c : kCases) {
    const WheelOdometry u{c.left_m / kGeometry.wheel_radius_m,
                          c.right_m / kGeometry.wheel_radius_m};
    const MotionPrediction prediction = PredictMotion(c.x, u, kGeometry, MotionNoiseOptions{});

    Eigen::Matrix3d F_numeric;
    for (int j = 0; j < 3; ++j) {
      Pose2 plus = c.x, minus = c.x;
      plus[j] += kStep;
      minus[j] -= kStep;
      F_numeric.col(j) =
          Difference(MeanAfter(plus, c.left_m, c.right_m), MeanAfter(minus, c.left_m, c.right_m)) /
          (2 * kStep);
    }
    Eigen::Matrix<double, 3, 2> G_numeric;
    G_numeric.col(0) = Difference(MeanAfter(c.x, c.left_m + kStep, c.right_m),
                                  MeanAfter(c.x, c.left_m - kStep, c.right_m)) /
                       (2 * kStep);
    G_numeric.col(1) = Difference(MeanAfter(c.x, c.left_m, c.right_m + kStep),
                                  MeanAfter(c.x, c.left_m, c.right_m - kStep)) /
                       (2 * kStep);

    EXPECT_LT((prediction.F - F_numeric).cwiseAbs().maxCoeff(), 1e-6) << "x = " << c.x.transpose();
    EXPECT_LT((prediction.G - G_numeric).cwiseAbs().maxCoeff(), 1e-6) << "x = " << c.x.transpose();
  }
}

TEST(PredictMotion, ScaleJacobianMatchesFiniteDifferences) {
  // Ground travel = encoder travel * (1 + b): B = d f / d (b_left, b_right) at b = 0. The
  // step keeps the perturbed turn well above where the arc formula cancels.
  constexpr double kStep = 1e-4;
  for (const Case& c : kCases) {
    const WheelOdometry u{c.left_m / kGeometry.wheel_radius_m,
                          c.right_m / kGeometry.wheel_radius_m};
    const MotionPrediction prediction = PredictMotion(c.x, u, kGeometry, MotionNoiseOptions{});
    Eigen::Matrix<double, 3, 2> B_numeric;
    B_numeric.col(0) = Difference(MeanAfter(c.x, c.left_m * (1 + kStep), c.right_m),
                                  MeanAfter(c.x, c.left_m * (1 - kStep), c.right_m)) /
                       (2 * kStep);
    B_numeric.col(1) = Difference(MeanAfter(c.x, c.left_m, c.right_m * (1 + kStep)),
                                  MeanAfter(c.x, c.left_m, c.right_m * (1 - kStep))) /
                       (2 * kStep);
    EXPECT_LT((prediction.B - B_numeric).cwiseAbs().maxCoeff(), 1e-7) << "x = " << c.x.transpose();
  }
}

TEST(PredictMotion, MeanIsTheExactArc) {
  for (const Case& c : kCases) {
    const Pose2 expected = IntegrateDiffDrive(c.x, c.left_m, c.right_m, kGeometry.wheel_base_m);
    EXPECT_LT(Difference(MeanAfter(c.x, c.left_m, c.right_m), expected).norm(), 1e-12);
  }
}

TEST(PredictMotion, EncoderRadiansScaleByWheelRadius) {
  const WheelOdometry one_turn{2 * std::numbers::pi, 2 * std::numbers::pi};
  const Pose2 mean = PredictMotion(Pose2::Zero(), one_turn, kGeometry, MotionNoiseOptions{}).mean;
  EXPECT_NEAR(mean[kX], 2 * std::numbers::pi * kGeometry.wheel_radius_m, 1e-12);
  EXPECT_NEAR(mean[kY], 0.0, 1e-12);
}

TEST(PredictMotion, WheelSlipNoiseIsNearZeroAtRest) {
  const MotionPrediction prediction =
      PredictMotion(Pose2(1.0, 2.0, 0.3), WheelOdometry{0.0, 0.0}, kGeometry, MotionNoiseOptions{});
  // Only the variance floor remains: about 2 * 1e-10 / wheel_base^2 on theta.
  EXPECT_LT(prediction.Q.cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_TRUE(prediction.F.isIdentity(1e-15));
}

TEST(PredictMotion, WheelSlipNoiseGrowsWithTravel) {
  MotionNoiseOptions noise;
  noise.floor_variance_m2 = 0.0;  // the floor would blur the ratio
  const Pose2 x(0.0, 0.0, 0.4);
  const Eigen::Matrix3d Q_short = PredictMotion(x, {0.1, 0.1}, kGeometry, noise).Q;
  const Eigen::Matrix3d Q_long = PredictMotion(x, {0.4, 0.4}, kGeometry, noise).Q;
  EXPECT_GT(Q_short.trace(), 0.0);
  EXPECT_GT(Q_long.trace(), 10.0 * Q_short.trace());
  // The heading row of G is constant, so its variance scales exactly with travel squared.
  EXPECT_NEAR(Q_long(kTheta, kTheta) / Q_short(kTheta, kTheta), 16.0, 1e-9);
}

TEST(PredictMotion, CommonScaleErrorInflatesTravelNotTurn) {
  MotionNoiseOptions none;
  none.slip_sigma = 0.0;
  none.floor_variance_m2 = 0.0;
  MotionNoiseOptions scale = none;
  scale.scale_sigma = 0.05;
  // Straight along +x: both wheels move alike, so a common scale error is pure x uncertainty.
  const WheelOdometry u{0.5, 0.5};
  const Eigen::Matrix3d Q = PredictMotion(Pose2::Zero(), u, kGeometry, scale).Q;
  const double travel_m = 0.5 * kGeometry.wheel_radius_m;
  EXPECT_NEAR(Q(kX, kX), std::pow(0.05 * travel_m, 2), 1e-12);
  EXPECT_NEAR(Q(kTheta, kTheta), 0.0, 1e-15);
  EXPECT_NEAR(Q(kY, kY), 0.0, 1e-15);
  EXPECT_TRUE(PredictMotion(Pose2::Zero(), u, kGeometry, none).Q.isZero(1e-15));
}

TEST(PredictMotion, ConstantModelIsThePaperQ) {
  MotionNoiseOptions noise;
  noise.model = MotionNoiseOptions::Model::kConstant;
  const Eigen::Matrix3d Q = PredictMotion(Pose2::Zero(), {0.0, 0.0}, kGeometry, noise).Q;
  EXPECT_TRUE(Q.isApprox(Eigen::Vector3d(0.01, 0.01, 0.005).asDiagonal().toDenseMatrix()));
}

}  // namespace
}  // namespace swarm::estimation
