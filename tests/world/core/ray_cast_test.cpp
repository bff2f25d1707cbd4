#include "world/core/ray_cast.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <vector>

namespace swarm::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

// A vertical wall at x = 2 from y = -1 to y = 1.
std::vector<Segment> WallAtTwo() {
  return {{Eigen::Vector2d(2.0, -1.0), Eigen::Vector2d(2.0, 1.0)}};
}

TEST(CastRay, HitsAWallAtItsDistance) {
  const std::vector<Segment> walls = WallAtTwo();
  EXPECT_NEAR(CastRay(walls, {}, Eigen::Vector2d::Zero(), 0.0, 10.0), 2.0, 1e-12);
  const double angle = 20.0 * kPi / 180.0;
  EXPECT_NEAR(CastRay(walls, {}, Eigen::Vector2d::Zero(), angle, 10.0), 2.0 / std::cos(angle),
              1e-12);
  EXPECT_NEAR(CastRay(walls, {}, Eigen::Vector2d(0.5, 0.5), 0.0, 10.0), 1.5, 1e-12);
}

TEST(CastRay, MissesWhatIsBesideBehindOrParallel) {
  const std::vector<Segment> walls = WallAtTwo();
  EXPECT_EQ(CastRay(walls, {}, Eigen::Vector2d::Zero(), kPi / 4.0 + 0.01, 10.0), kInf);
  EXPECT_EQ(CastRay(walls, {}, Eigen::Vector2d::Zero(), kPi, 10.0), kInf);
  EXPECT_EQ(CastRay(walls, {}, Eigen::Vector2d(2.0, -5.0), kPi / 2.0, 10.0), kInf);
}

TEST(CastRay, BeyondMaxRangeIsInfinity) {
  const std::vector<Segment> walls = WallAtTwo();
  EXPECT_EQ(CastRay(walls, {}, Eigen::Vector2d::Zero(), 0.0, 1.99), kInf);
  EXPECT_NEAR(CastRay(walls, {}, Eigen::Vector2d::Zero(), 0.0, 2.0), 2.0, 1e-12);
  EXPECT_EQ(CastRay({}, {}, Eigen::Vector2d::Zero(), 0.0, 100.0), kInf);
}

TEST(CastRay, HitsTheNearFaceOfABox) {
  Arena arena;
  arena.boxes.push_back({Eigen::Vector2d(3.0, 0.0), 1.0});
  const std::vector<Segment> segments = arena.AllSegments();
  EXPECT_NEAR(CastRay(segments, {}, Eigen::Vector2d::Zero(), 0.0, 5.6), 2.5, 1e-12);
  // Straight down from above the box: its top face at y = 0.5.
  EXPECT_NEAR(CastRay(segments, {}, Eigen::Vector2d(3.2, 2.0), -kPi / 2.0, 5.6), 1.5, 1e-12);
  // Behind the box is the outer boundary at 7.5.
  EXPECT_NEAR(CastRay(segments, {}, Eigen::Vector2d(0.0, 1.0), 0.0, 10.0), 7.5, 1e-12);
}

TEST(CastRay, HitsADiscAndTheNearerObstacleWins) {
  const std::vector<Disc> discs = {{Eigen::Vector2d(1.0, 0.0), 0.25}};
  EXPECT_NEAR(CastRay({}, discs, Eigen::Vector2d::Zero(), 0.0, 5.0), 0.75, 1e-12);
  EXPECT_NEAR(CastRay(WallAtTwo(), discs, Eigen::Vector2d::Zero(), 0.0, 5.0), 0.75, 1e-12);
  EXPECT_EQ(CastRay({}, discs, Eigen::Vector2d::Zero(), kPi, 5.0), kInf);
  // Tangent-ish miss: the ray passes 0.26 m from the centre.
  EXPECT_EQ(CastRay({}, discs, Eigen::Vector2d(0.0, 0.26), 0.0, 5.0), kInf);
  const std::vector<Disc> far_disc = {{Eigen::Vector2d(1.5, 0.0), 0.25}};
  EXPECT_NEAR(CastRay(WallAtTwo(), far_disc, Eigen::Vector2d::Zero(), 0.0, 5.0), 1.25, 1e-12);
}

TEST(CastRay, OriginInsideADiscIsBlocked) {
  const std::vector<Disc> discs = {{Eigen::Vector2d(0.1, 0.0), 0.25}};
  EXPECT_EQ(CastRay({}, discs, Eigen::Vector2d::Zero(), 1.0, 5.0), 0.0);
}

TEST(CastRay, DoesNotSlipThroughASharedCorner) {
  const std::vector<Segment> corner = {{Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(1.0, -1.0)},
                                       {Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(-1.0, 1.0)}};
  EXPECT_NEAR(CastRay(corner, {}, Eigen::Vector2d::Zero(), kPi / 4.0, 5.0), std::sqrt(2.0), 1e-9);
}

TEST(LineOfSight, BlockedByACrossingWallOnly) {
  const std::vector<Segment> walls = WallAtTwo();
  EXPECT_FALSE(LineOfSight(walls, Eigen::Vector2d::Zero(), Eigen::Vector2d(3.0, 0.0)));
  EXPECT_FALSE(LineOfSight(walls, Eigen::Vector2d(3.0, 0.5), Eigen::Vector2d(0.0, 0.0)));
  EXPECT_TRUE(LineOfSight(walls, Eigen::Vector2d::Zero(), Eigen::Vector2d(1.9, 0.0)));
  EXPECT_TRUE(LineOfSight(walls, Eigen::Vector2d::Zero(), Eigen::Vector2d(3.0, 3.0)));
  EXPECT_TRUE(LineOfSight(walls, Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(1.0, 1.0)));
  EXPECT_TRUE(LineOfSight({}, Eigen::Vector2d::Zero(), Eigen::Vector2d(3.0, 0.0)));
}

TEST(DistanceToSegment, PerpendicularEndAndDegenerate) {
  const Segment s{Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(2.0, 0.0)};
  EXPECT_NEAR(DistanceToSegment(Eigen::Vector2d(1.0, 0.5), s), 0.5, 1e-12);
  EXPECT_NEAR(DistanceToSegment(Eigen::Vector2d(1.0, -0.5), s), 0.5, 1e-12);
  EXPECT_NEAR(DistanceToSegment(Eigen::Vector2d(5.0, 4.0), s), 5.0, 1e-12);
  EXPECT_NEAR(DistanceToSegment(Eigen::Vector2d(-3.0, 0.0), s), 3.0, 1e-12);
  const Segment point{Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(1.0, 1.0)};
  EXPECT_NEAR(DistanceToSegment(Eigen::Vector2d(4.0, 5.0), point), 5.0, 1e-12);
}

// The budget from the brief: 40 segments x 667 beams x 3 robots per 32 ms step, well under 1 ms.
// Printed, and asserted only loosely so a loaded CI machine does not flake.
#if defined(__OPTIMIZE__)
constexpr int kRepeats = 200;
#else
constexpr int kRepeats = 5;
#endif
TEST(CastRay, ThreeFullScansOfThePaperArenaAreFast) {
  std::ifstream file(SWARM_PAPER_ARENA_CSV);
  const ArenaParseResult parsed = ParseArenaCsv(file, SWARM_PAPER_ARENA_CSV);
  ASSERT_TRUE(parsed.arena.has_value()) << parsed.error;
  const std::vector<Segment> segments = parsed.arena->AllSegments();
  ASSERT_EQ(segments.size(), 40u);
  const std::vector<Disc> discs = {{Eigen::Vector2d(3.5, -3.5), 0.25},
                                   {Eigen::Vector2d(-6.11, 3.74), 0.25}};
  const int repeats = kRepeats;
  double checksum = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < repeats; ++r) {
    for (int robot = 0; robot < 3; ++robot) {
      const Eigen::Vector2d origin(0.1 * robot, 0.05 * r / repeats);
      for (int beam = 0; beam < 667; ++beam) {
        const double angle = -2.0 * kPi / 3.0 + beam * (4.0 * kPi / 3.0) / 666.0;
        const double range = CastRay(segments, discs, origin, angle, 5.6);
        if (std::isfinite(range)) checksum += range;
      }
    }
  }
  const double per_step_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      repeats;
  std::printf("3 x 667 beams x 40 segments: %.3f ms per step (checksum %.1f)\n", per_step_ms,
              checksum);
  EXPECT_GT(checksum, 0.0);
#if defined(__OPTIMIZE__)  // unoptimised (sanitizer) builds are 400x slower; timing means nothing
  EXPECT_LT(per_step_ms, 10.0);
#endif
}

}  // namespace
}  // namespace swarm::world
