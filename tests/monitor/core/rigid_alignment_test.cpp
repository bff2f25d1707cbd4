#include "monitor/core/rigid_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace swarm::monitor {
namespace {

std::vector<Eigen::Vector2d> Swarm() {
  return {{0.0, 0.0}, {3.0, 1.0}, {-2.0, 4.0}, {1.5, -3.0}, {-4.0, -1.0}};
}

TEST(AlignRigid2D, RecoversAKnownMotionExactly) {
  const Rigid2 motion{0.7, Eigen::Vector2d(1.2, -0.4)};
  const std::vector<Eigen::Vector2d> truth = Swarm();
  // The estimate is the truth seen in a rotated, shifted frame: no error within the swarm.
  std::vector<Eigen::Vector2d> estimated;
  const Rigid2 inverse{-0.7, Eigen::Vector2d::Zero()};
  for (const Eigen::Vector2d& g : truth) estimated.push_back(inverse.Apply(g - motion.translation_m));
  const auto alignment = AlignRigid2D(estimated, truth);
  ASSERT_TRUE(alignment.has_value());
  EXPECT_NEAR(alignment->rotation_rad, 0.7, 1e-12);
  EXPECT_TRUE(alignment->translation_m.isApprox(motion.translation_m, 1e-12));
  for (size_t i = 0; i < truth.size(); ++i) {
    EXPECT_LT((alignment->Apply(estimated[i]) - truth[i]).norm(), 1e-12);
  }
}

TEST(AlignRigid2D, IsTheLeastSquaresMotion) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.1);
  const std::vector<Eigen::Vector2d> truth = Swarm();
  std::vector<Eigen::Vector2d> estimated;
  const Rigid2 frame{-2.5, Eigen::Vector2d(5.0, 2.0)};
  for (const Eigen::Vector2d& g : truth) {
    estimated.push_back(frame.Apply(g) + Eigen::Vector2d(noise(rng), noise(rng)));
  }
  const auto best = AlignRigid2D(estimated, truth);
  ASSERT_TRUE(best.has_value());
  const auto cost = [&](const Rigid2& r) {
    double sum = 0.0;
    for (size_t i = 0; i < truth.size(); ++i) sum += (r.Apply(estimated[i]) - truth[i]).squaredNorm();
    return sum;
  };
  // Any nudge of the rotation or translation costs more: a minimum, not just a stationary point.
  for (const double d_phi : {-1e-3, 1e-3}) {
    EXPECT_GT(cost({best->rotation_rad + d_phi, best->translation_m}), cost(*best));
  }
  for (const Eigen::Vector2d& d_t : {Eigen::Vector2d(1e-3, 0), Eigen::Vector2d(0, -1e-3)}) {
    EXPECT_GT(cost({best->rotation_rad, best->translation_m + d_t}), cost(*best));
  }
  EXPECT_LT(cost(*best), 5 * 0.02 * 2);  // about the noise: 5 points, 2 axes, 0.1^2 each
}

TEST(AlignRigid2D, RefusesWhatHasNoRotation) {
  EXPECT_FALSE(AlignRigid2D({{1.0, 1.0}}, {{0.0, 0.0}}).has_value());
  EXPECT_FALSE(AlignRigid2D({{1.0, 1.0}, {1.0, 1.0}}, {{0.0, 0.0}, {1.0, 0.0}}).has_value());
  EXPECT_FALSE(AlignRigid2D({{0.0, 0.0}, {1.0, 0.0}}, {{0.0, 0.0}}).has_value());
  EXPECT_FALSE(
      AlignRigid2D({{0.0, 0.0}, {std::nan(""), 0.0}}, {{0.0, 0.0}, {1.0, 0.0}}).has_value());
}

}  // namespace
}  // namespace swarm::monitor
