#include "agent/core/estimation/stacked_update.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

namespace swarm::estimation {
namespace {

// A measurement of the first `m` of three states, z = x + `offset`, noise `variance` I.
struct FakeObservation {
  int m = 1;
  double offset = 0.0;
  double variance = 1.0;
  bool valid = true;
  bool gate = true;
};

class FakeBatch {
 public:
  explicit FakeBatch(std::vector<FakeObservation> observations)
      : observations_(std::move(observations)) {
    for (const FakeObservation& o : observations_) {
      noises_.push_back(Eigen::MatrixXd::Identity(o.m, o.m) * o.variance);
    }
  }
  const std::vector<FakeObservation>& observations() const { return observations_; }
  std::optional<LinearizedRows> Linearize(const FakeObservation& o) const {
    if (!o.valid) return std::nullopt;
    LinearizedRows rows;
    rows.nu = Eigen::VectorXd::Constant(o.m, o.offset);
    rows.H = Eigen::MatrixXd::Identity(o.m, 3);
    rows.R = &noises_[static_cast<size_t>(&o - observations_.data())];
    rows.gate = o.gate;
    return rows;
  }

 private:
  std::vector<FakeObservation> observations_;
  std::vector<Eigen::MatrixXd> noises_;
};

TEST(StackedUpdate, CountsInvalidAndGatedAndStacksTheRest) {
  const FakeBatch batch({{.m = 2, .offset = 0.1},
                         {.m = 1, .valid = false},
                         {.m = 1, .offset = 50.0},                 // far outside the gate
                         {.m = 1, .offset = 50.0, .gate = false},  // the same, ungated
                         {.m = 3, .offset = -0.2, .variance = 2.0}});
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
  CorrectionReport report;
  const std::optional<StackedUpdate> update = BuildStackedUpdate(
      batch.observations(), [&](const FakeObservation& o) { return batch.Linearize(o); }, P, 0.99,
      &report);
  ASSERT_TRUE(update.has_value());
  EXPECT_EQ(report.rejected_invalid, 1);
  EXPECT_EQ(report.gated, 1);
  EXPECT_EQ(update->measurements, 3);
  ASSERT_EQ(update->nu.size(), 6);
  EXPECT_EQ(update->nu, (Eigen::VectorXd(6) << 0.1, 0.1, 50.0, -0.2, -0.2, -0.2).finished());
  ASSERT_EQ(update->H.rows(), 6);
  EXPECT_EQ(update->H.middleRows(3, 3), Eigen::MatrixXd::Identity(3, 3));
  Eigen::MatrixXd R = Eigen::MatrixXd::Identity(6, 6);
  R.bottomRightCorner(3, 3) *= 2.0;
  EXPECT_EQ(update->R, R);
  EXPECT_EQ(update->R_shared.size(), 0);  // no row has a shared part
}

TEST(StackedUpdate, NothingLeftIsNoUpdate) {
  const FakeBatch batch({{.valid = false}, {.offset = 50.0}});
  CorrectionReport report;
  EXPECT_FALSE(BuildStackedUpdate(
                   batch.observations(),
                   [&](const FakeObservation& o) { return batch.Linearize(o); },
                   Eigen::Matrix3d::Identity().eval(), 0.99, &report)
                   .has_value());
  EXPECT_EQ(report.rejected_invalid, 1);
  EXPECT_EQ(report.gated, 1);
}

// Rows of one source share its error J P_o J^T: they are correlated with each other through it.
// Rows of different sources are not; each row's own noise is R - R_shared.
TEST(StackedUpdate, SharedPartsAreCorrelatedWithinOneSource) {
  const Measurement::SharedSource a{Pose2(1, 2, 0), Eigen::Matrix3d::Identity() * 0.1,
                                    Eigen::MatrixXd::Identity(2, 3)};
  const Measurement::SharedSource a_again = a;  // the same estimate by another route
  const Measurement::SharedSource b{Pose2(3, 2, 0), Eigen::Matrix3d::Identity() * 0.2,
                                    Eigen::MatrixXd::Identity(2, 3)};
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(2, 2) * 0.5;
  const auto rows_of = [&](const Measurement::SharedSource& source) {
    LinearizedRows rows;
    rows.nu = Eigen::Vector2d(0.1, 0.2);
    rows.H = Eigen::MatrixXd::Identity(2, 3);
    rows.R = &R;
    rows.R_shared = source.jacobian * source.covariance * source.jacobian.transpose();
    rows.source = &source;
    return rows;
  };
  const StackedUpdate update = StackRows({rows_of(a), rows_of(b), rows_of(a_again)});
  ASSERT_EQ(update.R_shared.rows(), 6);
  const Eigen::Matrix2d I2 = Eigen::Matrix2d::Identity();
  EXPECT_EQ(update.R.block(0, 0, 2, 2), (0.5 - 0.1) * I2);
  EXPECT_EQ(update.R.block(2, 2, 2, 2), (0.5 - 0.2) * I2);
  EXPECT_EQ(update.R.block(0, 2, 2, 2), Eigen::Matrix2d::Zero());
  EXPECT_EQ(update.R_shared.block(0, 0, 2, 2), 0.1 * I2);
  EXPECT_EQ(update.R_shared.block(0, 4, 2, 2), 0.1 * I2);  // a and a again
  EXPECT_EQ(update.R_shared.block(4, 0, 2, 2), 0.1 * I2);
  EXPECT_EQ(update.R_shared.block(0, 2, 2, 2), Eigen::Matrix2d::Zero());  // a and b
  EXPECT_EQ(update.R_shared.block(2, 4, 2, 2), Eigen::Matrix2d::Zero());
}

TEST(StackedUpdate, JosephFormHoldsForAnyGainAndIsExactlySymmetric) {
  Eigen::Matrix<double, 5, 5> P;
  P.setRandom();
  P = (P * P.transpose()).eval() + Eigen::Matrix<double, 5, 5>::Identity();
  const Eigen::MatrixXd H = Eigen::MatrixXd::Random(2, 3);  // observes the first 3 of 5
  const Eigen::MatrixXd R = Eigen::Vector2d(0.3, 0.7).asDiagonal();
  const Eigen::MatrixXd K = Eigen::MatrixXd::Random(5, 2);  // not the optimal gain
  Eigen::MatrixXd H_full = Eigen::MatrixXd::Zero(2, 5);
  H_full.leftCols(3) = H;
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(5, 5) - K * H_full;
  const Eigen::MatrixXd expected = I_KH * P * I_KH.transpose() + K * R * K.transpose();
  const Eigen::Matrix<double, 5, 5> posterior = JosephUpdate(P, K, H, R);
  EXPECT_LT((posterior - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(posterior, posterior.transpose());
}

TEST(StackedUpdate, SymmetrizedIsExactlySymmetricForDynamicMatrices) {
  Eigen::MatrixXd P(4, 4);
  P << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16;
  P = Symmetrized(P);
  EXPECT_EQ(P, P.transpose());
  EXPECT_EQ(P(0, 1), 3.5);
}

TEST(StackedUpdate, WrapHeadingLeavesInRangeAnglesExact) {
  for (const double angle : {1e-20, 0.3, -3.0, -std::numbers::pi, 3.14159}) {
    EXPECT_EQ(WrapHeading(angle), angle) << angle;
  }
  EXPECT_NEAR(WrapHeading(4.0), 4.0 - 2.0 * std::numbers::pi, 1e-15);
  EXPECT_NEAR(WrapHeading(std::numbers::pi), -std::numbers::pi, 1e-15);
  EXPECT_NEAR(WrapHeading(-7.0), -7.0 + 2.0 * std::numbers::pi, 1e-15);
}

}  // namespace
}  // namespace swarm::estimation
