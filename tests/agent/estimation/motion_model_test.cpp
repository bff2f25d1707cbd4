#include "agent/core/estimation/motion_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include <numbers>

#include "agent/core/estimation/joint_pose_ekf.h"
#include "agent/core/estimation/pose_ekf.h"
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

// Velocity odometry: (v, w) held for dt.
struct VelocityCase {
  Pose2 x;
  double v_mps;
  double w_radps;
  double dt_s;
};

// Straight, gentle arc, sharp arc, turn on the spot, reverse, across the +-pi cut, long step.
const VelocityCase kVelocityCases[] = {
    {Pose2(0.0, 0.0, 0.0), 0.2, 0.0, 0.015},    {Pose2(1.0, -2.0, 0.7), 0.1, 0.3, 0.015},
    {Pose2(-3.0, 0.5, -2.0), 0.05, -1.5, 0.02}, {Pose2(0.2, 0.3, 1.2), 0.0, 0.8, 0.015},
    {Pose2(0.0, 1.0, 2.5), -0.1, 0.2, 0.015},   {Pose2(4.0, 4.0, 3.1), 0.2, 0.5, 1.0},
};

Pose2 VelocityMeanAfter(const Pose2& x, double travel_m, double turn_rad, double dt_s) {
  return PredictVelocityMotion(x, VelocityOdometry{travel_m / dt_s, turn_rad / dt_s, dt_s},
                               VelocityNoiseOptions{})
      .mean;
}

TEST(PredictVelocityMotion, JacobiansMatchFiniteDifferences) {
  constexpr double kStep = 1e-6;
  for (const VelocityCase& c : kVelocityCases) {
    const double d = c.v_mps * c.dt_s;
    const double a = c.w_radps * c.dt_s;
    const MotionPrediction prediction = PredictVelocityMotion(
        c.x, VelocityOdometry{c.v_mps, c.w_radps, c.dt_s}, VelocityNoiseOptions{});
    Eigen::Matrix3d F_numeric;
    for (int j = 0; j < 3; ++j) {
      Pose2 plus = c.x, minus = c.x;
      plus[j] += kStep;
      minus[j] -= kStep;
      F_numeric.col(j) = Difference(VelocityMeanAfter(plus, d, a, c.dt_s),
                                    VelocityMeanAfter(minus, d, a, c.dt_s)) /
                         (2 * kStep);
    }
    Eigen::Matrix<double, 3, 2> G_numeric;
    G_numeric.col(0) = Difference(VelocityMeanAfter(c.x, d + kStep, a, c.dt_s),
                                  VelocityMeanAfter(c.x, d - kStep, a, c.dt_s)) /
                       (2 * kStep);
    G_numeric.col(1) = Difference(VelocityMeanAfter(c.x, d, a + kStep, c.dt_s),
                                  VelocityMeanAfter(c.x, d, a - kStep, c.dt_s)) /
                       (2 * kStep);
    EXPECT_LT((prediction.F - F_numeric).cwiseAbs().maxCoeff(), 1e-6) << "x = " << c.x.transpose();
    EXPECT_LT((prediction.G - G_numeric).cwiseAbs().maxCoeff(), 1e-6) << "x = " << c.x.transpose();
    EXPECT_TRUE(prediction.B.isZero(0.0));
  }
}

TEST(PredictVelocityMotion, MeanIsTheArcOfTheEquivalentWheels) {
  // v, w for dt is the arc of wheels travelling (v -+ w B / 2) dt on any wheel base B.
  constexpr double kBase = 0.3;
  for (const VelocityCase& c : kVelocityCases) {
    const double left_m = (c.v_mps - 0.5 * kBase * c.w_radps) * c.dt_s;
    const double right_m = (c.v_mps + 0.5 * kBase * c.w_radps) * c.dt_s;
    const Pose2 expected = IntegrateDiffDrive(c.x, left_m, right_m, kBase);
    EXPECT_LT(Difference(VelocityMeanAfter(c.x, c.v_mps * c.dt_s, c.w_radps * c.dt_s, c.dt_s),
                         expected)
                  .norm(),
              1e-12);
  }
}

TEST(PredictVelocityMotion, StraightLineMovesAlongHeadingWithTravelNoiseAlongIt) {
  VelocityNoiseOptions noise;
  noise.v_fraction = 0.1;
  noise.v_floor = 0.01;
  noise.w_fraction = 0.0;
  noise.w_floor = 0.0;
  const double heading = std::numbers::pi / 2;
  const MotionPrediction p =
      PredictVelocityMotion(Pose2(1.0, 2.0, heading), VelocityOdometry{0.5, 0.0, 2.0}, noise);
  EXPECT_NEAR(p.mean[kX], 1.0, 1e-12);
  EXPECT_NEAR(p.mean[kY], 3.0, 1e-12);
  EXPECT_NEAR(p.mean[kTheta], heading, 1e-12);
  // sigma_v = 0.1 * 0.5 + 0.01 = 0.06, var(d) = sigma_v^2 dt, all of it along +y.
  EXPECT_NEAR(p.Q(kY, kY), 0.06 * 0.06 * 2.0, 1e-12);
  EXPECT_NEAR(p.Q(kX, kX), 0.0, 1e-15);
  EXPECT_NEAR(p.Q(kTheta, kTheta), 0.0, 1e-15);
  EXPECT_NEAR(p.F(kX, kTheta), -1.0, 1e-12);  // a heading error swings the 1 m travel sideways
}

TEST(PredictVelocityMotion, TurnOnTheSpotKeepsPositionAndGrowsHeadingNoise) {
  VelocityNoiseOptions noise;
  noise.v_floor = 0.002;
  noise.w_fraction = 0.2;
  noise.w_floor = 0.01;
  const double dt = std::numbers::pi / 2;
  const MotionPrediction p =
      PredictVelocityMotion(Pose2(0.5, -0.5, 3.0), VelocityOdometry{0.0, 1.0, dt}, noise);
  EXPECT_NEAR(p.mean[kX], 0.5, 1e-12);
  EXPECT_NEAR(p.mean[kY], -0.5, 1e-12);
  EXPECT_NEAR(p.mean[kTheta], WrapAngle(3.0 + dt), 1e-12);
  EXPECT_TRUE(p.F.isIdentity(1e-15));
  EXPECT_NEAR(p.Q(kTheta, kTheta), 0.21 * 0.21 * dt, 1e-12);
  // Only the floor's travel noise, along the mean heading of the turn.
  const double mid = 3.0 + 0.5 * dt;
  const double sinc = std::sin(0.5 * dt) / (0.5 * dt);
  EXPECT_NEAR(p.Q(kX, kX), std::pow(0.002 * std::cos(mid) * sinc, 2) * dt, 1e-12);
}

TEST(PredictVelocityMotion, NoiseIsTheSameWhateverTheOdometryRate) {
  // Straight driving without heading noise: 100 steps of 10 ms or one of 1 s give the same
  // travel and the same variance along it.
  VelocityNoiseOptions noise;
  noise.w_fraction = 0.0;
  noise.w_floor = 0.0;
  Pose2 x = Pose2::Zero();
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 100; ++i) {
    const MotionPrediction p = PredictVelocityMotion(x, VelocityOdometry{0.3, 0.0, 0.01}, noise);
    x = p.mean;
    P = p.F * P * p.F.transpose() + p.Q;
  }
  const MotionPrediction once = PredictVelocityMotion(Pose2::Zero(), {0.3, 0.0, 1.0}, noise);
  EXPECT_LT((x - once.mean).norm(), 1e-12);
  EXPECT_NEAR(P(kX, kX), once.Q(kX, kX), 1e-12);
  EXPECT_GT(P(kX, kX), 0.0);
}

TEST(PredictVelocityMotion, GainsScaleTheMeanNotTheNoise) {
  VelocityNoiseOptions gains;
  gains.v_gain = 1.1;
  gains.w_gain = 0.9;
  const VelocityOdometry u{0.2, 0.5, 0.5};
  const MotionPrediction scaled = PredictVelocityMotion(Pose2::Zero(), u, gains);
  const MotionPrediction expected = PredictVelocityMotion(
      Pose2::Zero(), VelocityOdometry{0.22, 0.45, 0.5}, VelocityNoiseOptions{});
  EXPECT_LT((scaled.mean - expected.mean).norm(), 1e-12);
  EXPECT_NEAR(scaled.Q(kTheta, kTheta),
              std::pow(0.1 * 0.5 + 0.005, 2) * 0.5, 1e-12);  // noise of the reported w
}

TEST(PredictVelocityMotion, StandingStillKeepsTheFloorsUncertainty) {
  const MotionPrediction p =
      PredictVelocityMotion(Pose2(1.0, 1.0, 0.2), VelocityOdometry{0.0, 0.0, 1.0}, {});
  EXPECT_TRUE(p.mean.isApprox(Pose2(1.0, 1.0, 0.2)));
  EXPECT_NEAR(p.Q(kTheta, kTheta), 0.005 * 0.005, 1e-15);
  EXPECT_NEAR(p.Q(kX, kX) + p.Q(kY, kY), 0.005 * 0.005, 1e-15);
}

TEST(PoseEkfVelocityPredict, IsThePredictionOfTheVelocityModel) {
  const Pose2 x0(1.0, -1.0, 0.4);
  const Eigen::Matrix3d P0 = Eigen::Vector3d(0.01, 0.02, 0.003).asDiagonal();
  const VelocityOdometry u{0.25, -0.3, 0.015};
  const VelocityNoiseOptions noise;
  PoseEkf ekf(x0, P0);
  ekf.Predict(u, noise);
  const MotionPrediction p = PredictVelocityMotion(x0, u, noise);
  EXPECT_LT((ekf.state() - p.mean).norm(), 1e-15);
  EXPECT_LT((ekf.covariance() - (p.F * P0 * p.F.transpose() + p.Q)).cwiseAbs().maxCoeff(),
            1e-15);
}

TEST(PoseEkfVelocityPredict, WheelScaleStatesAreCarriedNotDriven) {
  PoseEkf ekf(Pose2::Zero(), Eigen::Matrix3d::Identity() * 0.01, 0.02);
  ekf.Predict(VelocityOdometry{0.3, 0.1, 1.0}, VelocityNoiseOptions{});
  // No wheel travel: the pose stays uncorrelated with the wheel-scale states.
  EXPECT_TRUE(ekf.pose_scale_covariance().isZero(0.0));
  EXPECT_NEAR(ekf.augmented_covariance()(3, 3), 0.02 * 0.02, 1e-15);
}

TEST(JointPoseEkfVelocityPredict, MovesOnlyThatRobotAsAPoseEkfWould) {
  const Eigen::Matrix3d P0 = Eigen::Matrix3d::Identity() * 0.01;
  JointPoseEkf joint({Pose2::Zero(), Pose2(1.0, 1.0, 0.0)}, {P0, P0});
  PoseEkf alone(Pose2(1.0, 1.0, 0.0), P0);
  const VelocityOdometry u{0.2, 0.4, 0.5};
  joint.Predict(1, u, VelocityNoiseOptions{});
  alone.Predict(u, VelocityNoiseOptions{});
  EXPECT_TRUE(joint.pose(0).isApprox(Pose2::Zero()));
  EXPECT_TRUE(joint.covariance(0).isApprox(P0));
  EXPECT_LT((joint.pose(1) - alone.state()).norm(), 1e-15);
  EXPECT_LT((joint.covariance(1) - alone.covariance()).cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace swarm::estimation
