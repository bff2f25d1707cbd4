#include "world/core/world_sim.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace swarm::world {
namespace {

constexpr double kPi = std::numbers::pi;

// An autopilot that always drives straight at full speed until something is very close.
WorldOptions StraightDriveOptions() {
  WorldOptions options;
  options.autopilot.steering_gain = 0.0;
  options.autopilot.jitter_rad_s = 0.0;
  options.slip.random_sigma = 0.0;
  return options;
}

Arena EmptyArena() { return Arena{}; }

TEST(WorldSim, InitialFramesAreAtTheStartWithZeroEncoders) {
  const WorldSim sim(EmptyArena(), {{7, Pose2(1.0, 2.0, 0.5)}}, WorldOptions{});
  ASSERT_EQ(sim.initial_frames().size(), 1u);
  const SensorFrame& frame = sim.initial_frames()[0];
  EXPECT_EQ(frame.robot_id, 7);
  EXPECT_EQ(frame.step, 0);
  EXPECT_EQ(frame.stamp_s, 0.0);
  EXPECT_EQ(frame.encoder_left_rad, 0.0);
  EXPECT_EQ(frame.encoder_right_rad, 0.0);
  EXPECT_NEAR(frame.imu_yaw_rad, 0.5, 0.1);
  EXPECT_EQ(frame.lidar_ranges_m.size(), 667u);
  EXPECT_FALSE(frame.has_peer_fix);
  EXPECT_EQ(sim.step(), 0);
  EXPECT_EQ(sim.true_poses()[0], Pose2(1.0, 2.0, 0.5));
}

TEST(WorldSim, WithoutSlipTruthIsTheEncoderOdometry) {
  WorldSim sim(EmptyArena(), {{0, Pose2(-5.0, 0.0, 0.0)}}, StraightDriveOptions());
  const DiffDriveGeometry geometry;
  Pose2 odometry = sim.true_poses()[0];
  SensorFrame previous = sim.initial_frames()[0];
  for (int k = 0; k < 200; ++k) {
    const SensorFrame frame = sim.Step()[0];
    odometry = IntegrateDiffDrive(
        odometry, geometry.wheel_radius_m * (frame.encoder_left_rad - previous.encoder_left_rad),
        geometry.wheel_radius_m * (frame.encoder_right_rad - previous.encoder_right_rad),
        geometry.wheel_base_m);
    ASSERT_NEAR((odometry - sim.true_poses()[0]).norm(), 0.0, 1e-9) << "step " << k + 1;
    previous = frame;
  }
  // Full speed straight ahead: 5 rad/s * 0.0975 m * 6.4 s.
  EXPECT_NEAR(sim.true_poses()[0][kX], -5.0 + 5.0 * 0.0975 * 6.4, 1e-9);
  EXPECT_NEAR(sim.true_poses()[0][kY], 0.0, 1e-12);
  EXPECT_EQ(sim.step(), 200);
  EXPECT_NEAR(sim.time_s(), 6.4, 1e-12);
}

TEST(WorldSim, HarshTerrainMovesTheTruthLessThanTheEncodersSay) {
  WorldOptions options = StraightDriveOptions();
  options.slip.left_scale = 0.9;
  options.slip.right_scale = 0.9;
  WorldSim sim(EmptyArena(), {{0, Pose2(-5.0, 0.0, 0.0)}}, options);
  SensorFrame frame;
  for (int k = 0; k < 200; ++k) frame = sim.Step()[0];
  const double encoder_distance = 0.0975 * 0.5 * (frame.encoder_left_rad + frame.encoder_right_rad);
  const double true_distance = sim.true_poses()[0][kX] + 5.0;
  EXPECT_NEAR(true_distance, 0.9 * encoder_distance, 1e-9);
  EXPECT_LT(true_distance, encoder_distance);
}

TEST(WorldSim, UnequalWheelScalesCurveTheTruth) {
  WorldOptions options = StraightDriveOptions();
  options.slip.left_scale = 0.95;  // the left wheel sinks in: the robot curves left
  WorldSim sim(EmptyArena(), {{0, Pose2(-5.0, 0.0, 0.0)}}, options);
  for (int k = 0; k < 50; ++k) sim.Step();
  EXPECT_GT(sim.true_poses()[0][kTheta], 0.0);
  EXPECT_GT(sim.true_poses()[0][kY], 0.0);
}

TEST(WorldSim, BlockedRobotStallsItsForwardMotion) {
  WorldOptions options = StraightDriveOptions();
  options.autopilot.stop_distance_m = 0.01;  // effectively blind: drives into the wall
  options.autopilot.clear_distance_m = 0.02;
  Arena arena;
  arena.walls.push_back({Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(1.0, 1.0)});
  WorldSim sim(arena, {{0, Pose2(0.0, 0.0, 0.0)}}, options);
  SensorFrame frame;
  for (int k = 0; k < 100; ++k) frame = sim.Step()[0];
  const double x = sim.true_poses()[0][kX];
  EXPECT_LE(x, 1.0 - options.robot_radius_m);
  EXPECT_GT(x, 1.0 - options.robot_radius_m - 0.1);
  EXPECT_GT(sim.blocked_steps(0), 40);
  // The encoders count only the steps the robot really drove: the odometry's distance is the
  // true one, not 100 steps of free-spinning wheels.
  const double encoder_distance = 0.0975 * 0.5 * (frame.encoder_left_rad + frame.encoder_right_rad);
  EXPECT_NEAR(encoder_distance, x, 0.02);
  EXPECT_LT(frame.encoder_left_rad, static_cast<double>(100 - sim.blocked_steps(0) + 1) * 5.0 * 0.032);
}

// Pushing straight into a wall on unequal wheels: while blocked the wheels do not turn, so
// neither the heading nor the encoders change. (Taking the yaw of the unstalled motion turned
// the robot by the forward command's scale asymmetry, which its encoders never saw.)
TEST(WorldSim, BlockedRobotTurnsOnlyAsItsEncodersSay) {
  WorldOptions options = StraightDriveOptions();
  options.autopilot.stop_distance_m = 0.01;  // effectively blind: drives into the wall
  options.autopilot.clear_distance_m = 0.02;
  options.slip.left_scale = 0.95;
  options.slip.random_sigma = 0.02;
  Arena arena;
  arena.walls.push_back({Eigen::Vector2d(1.0, -3.0), Eigen::Vector2d(1.0, 3.0)});
  WorldSim sim(arena, {{0, Pose2(0.0, 0.0, 0.0)}}, options);
  int64_t blocked_before = 0;
  double theta_before = 0.0;
  SensorFrame previous = sim.initial_frames()[0];
  int blocked_steps_checked = 0;
  for (int k = 0; k < 300; ++k) {
    const SensorFrame frame = sim.Step()[0];
    if (sim.blocked_steps(0) > blocked_before) {
      const double encoder_turn = (frame.encoder_right_rad - previous.encoder_right_rad) -
                                  (frame.encoder_left_rad - previous.encoder_left_rad);
      const double encoder_drive = (frame.encoder_right_rad - previous.encoder_right_rad) +
                                   (frame.encoder_left_rad - previous.encoder_left_rad);
      EXPECT_NEAR(encoder_turn, 0.0, 1e-12) << "step " << k + 1;  // straight command
      EXPECT_NEAR(encoder_drive, 0.0, 1e-12) << "step " << k + 1;
      EXPECT_NEAR(sim.true_poses()[0][kTheta], theta_before, 1e-12) << "step " << k + 1;
      ++blocked_steps_checked;
    }
    blocked_before = sim.blocked_steps(0);
    theta_before = sim.true_poses()[0][kTheta];
    previous = frame;
  }
  EXPECT_GT(blocked_steps_checked, 50);
}

TEST(WorldSim, RobotsDoNotDriveIntoEachOther) {
  WorldOptions options = StraightDriveOptions();
  options.autopilot.stop_distance_m = 0.01;
  options.autopilot.clear_distance_m = 0.02;
  WorldSim sim(EmptyArena(), {{0, Pose2(-1.0, 0.0, 0.0)}, {1, Pose2(1.0, 0.0, kPi)}}, options);
  for (int k = 0; k < 100; ++k) {
    sim.Step();
    ASSERT_GE((sim.true_poses()[0] - sim.true_poses()[1]).head<2>().norm(),
              2.0 * options.robot_radius_m);
  }
  EXPECT_GT(sim.blocked_steps(0) + sim.blocked_steps(1), 0);
}

// Side by side and converging, neither robot sees the other in its middle third: only pivoting
// on the contact lets them part.
TEST(WorldSim, RobotsThatMeetSideBySideDoNotDeadlock) {
  WorldSim sim(EmptyArena(), {{0, Pose2(0.0, -0.26, 0.3)}, {1, Pose2(0.0, 0.26, -0.3)}},
               WorldOptions{});
  for (int k = 0; k < 1000; ++k) sim.Step();
  EXPECT_GT(sim.blocked_steps(0) + sim.blocked_steps(1), 0);
  EXPECT_LT(sim.blocked_steps(0), 500);
  EXPECT_LT(sim.blocked_steps(1), 500);
  EXPECT_GT((sim.true_poses()[0] - sim.true_poses()[1]).head<2>().norm(), 1.0);
}

TEST(WorldSim, LidarSeesOtherRobots) {
  WorldOptions options;
  options.lidar.range_sigma_m = 0.0;
  const WorldSim sim(EmptyArena(), {{0, Pose2(0.0, 0.0, 0.0)}, {1, Pose2(2.0, 0.0, kPi)}}, options);
  EXPECT_NEAR(sim.initial_frames()[0].lidar_ranges_m[333], 1.75, 1e-6);
  EXPECT_NEAR(sim.initial_frames()[1].lidar_ranges_m[333], 1.75, 1e-6);
}

TEST(WorldSim, AutopilotTurnsAwayFromAWallTowardTheOpenSide) {
  WorldOptions options;
  options.autopilot.jitter_rad_s = 0.0;
  options.slip.random_sigma = 0.0;
  Arena arena;
  arena.walls.push_back({Eigen::Vector2d(0.7, -2.0), Eigen::Vector2d(0.7, 2.0)});    // ahead
  arena.walls.push_back({Eigen::Vector2d(-2.0, -0.6), Eigen::Vector2d(0.7, -0.6)});  // right
  WorldSim sim(arena, {{0, Pose2(0.0, 0.0, 0.0)}}, options);
  sim.Step();
  const Pose2 after_one = sim.true_poses()[0];
  EXPECT_NEAR(after_one[kX], 0.0, 1e-9);  // spinning in place, not driving on
  EXPECT_GT(after_one[kTheta], 0.0);
  for (int k = 0; k < 100; ++k) sim.Step();
  EXPECT_GT(sim.true_poses()[0][kTheta], kPi / 4.0);
}

TEST(WorldSim, PeerFixArrivesEveryPeriod) {
  WorldOptions options;
  WorldSim sim(EmptyArena(), {{0, Pose2(0.0, 0.0, 0.0)}}, options);
  std::vector<int64_t> fix_steps;
  for (int k = 0; k < 1000; ++k) {  // 32 s
    const SensorFrame frame = sim.Step()[0];
    if (frame.has_peer_fix) {
      fix_steps.push_back(frame.step);
      EXPECT_LT((frame.peer_fix_xy_m - sim.true_poses()[0].head<2>()).norm(), 0.15);
      EXPECT_EQ(frame.peer_fix_sigma_m, 0.02);
    }
  }
  ASSERT_EQ(fix_steps.size(), 8u);
  for (size_t i = 0; i < fix_steps.size(); ++i) {
    // 4 s / 32 ms = 125 steps; rounding may land a fix one step late.
    EXPECT_NEAR(static_cast<double>(fix_steps[i]), 125.0 * static_cast<double>(i + 1), 1.0);
  }

  options.peer_fix.enabled = false;
  WorldSim silent(EmptyArena(), {{0, Pose2(0.0, 0.0, 0.0)}}, options);
  for (int k = 0; k < 300; ++k) EXPECT_FALSE(silent.Step()[0].has_peer_fix);
}

bool SameFrame(const SensorFrame& a, const SensorFrame& b) {
  return a.robot_id == b.robot_id && a.step == b.step && a.stamp_s == b.stamp_s &&
         a.encoder_left_rad == b.encoder_left_rad && a.encoder_right_rad == b.encoder_right_rad &&
         a.imu_yaw_rad == b.imu_yaw_rad && a.lidar_ranges_m == b.lidar_ranges_m &&
         a.has_peer_fix == b.has_peer_fix && a.peer_fix_xy_m == b.peer_fix_xy_m &&
         a.peer_fix_sigma_m == b.peer_fix_sigma_m;
}

std::vector<RobotSpec> PaperRobots(const Arena& arena) {
  std::vector<RobotSpec> robots;
  for (size_t i = 0; i < arena.start_poses.size(); ++i) {
    robots.push_back({static_cast<int>(i), arena.start_poses[i]});
  }
  robots.push_back({static_cast<int>(robots.size()), Pose2(3.5, -3.5, kPi / 2.0)});
  return robots;
}

Arena PaperArena() {
  std::ifstream file(SWARM_PAPER_ARENA_CSV);
  ArenaParseResult parsed = ParseArenaCsv(file, SWARM_PAPER_ARENA_CSV);
  if (!parsed.arena) throw std::runtime_error(parsed.error);
  return std::move(*parsed.arena);
}

TEST(WorldSim, SameSeedGivesBitIdenticalFramesAndAnotherSeedDoesNot) {
  const Arena arena = PaperArena();
  WorldOptions options;
  options.seed = 1234;
  WorldSim a(arena, PaperRobots(arena), options);
  WorldSim b(arena, PaperRobots(arena), options);
  options.seed = 1235;
  WorldSim c(arena, PaperRobots(arena), options);
  for (size_t i = 0; i < a.initial_frames().size(); ++i) {
    EXPECT_TRUE(SameFrame(a.initial_frames()[i], b.initial_frames()[i]));
  }
  bool any_difference = false;
  for (int k = 0; k < 300; ++k) {
    const std::vector<SensorFrame> fa = a.Step();
    const std::vector<SensorFrame> fb = b.Step();
    const std::vector<SensorFrame> fc = c.Step();
    ASSERT_EQ(fa.size(), 3u);
    for (size_t i = 0; i < fa.size(); ++i) {
      ASSERT_TRUE(SameFrame(fa[i], fb[i])) << "step " << k + 1 << " robot " << i;
      any_difference = any_difference || !SameFrame(fa[i], fc[i]);
    }
  }
  EXPECT_EQ(a.true_poses(), b.true_poses());
  EXPECT_TRUE(any_difference);
  EXPECT_NE(a.true_poses(), c.true_poses());
}

TEST(ValidateWorldOptions, NamesTheBadField) {
  const Arena arena = PaperArena();
  const std::vector<RobotSpec> robots = PaperRobots(arena);
  EXPECT_EQ(ValidateWorldOptions(WorldOptions{}, arena, robots), "");

  const auto error_with = [&](auto mutate) {
    WorldOptions options;
    mutate(options);
    return ValidateWorldOptions(options, arena, robots);
  };
  EXPECT_EQ(error_with([](WorldOptions& o) { o.step_s = 0.0; }),
            "step_s = 0 (must be positive and finite)");
  EXPECT_EQ(error_with([](WorldOptions& o) { o.imu.yaw_sigma_rad = -0.1; }),
            "imu.yaw_sigma_rad = -0.1 (must be finite and >= 0)");
  EXPECT_EQ(error_with([](WorldOptions& o) { o.slip.left_scale = 0.0; }),
            "slip.left_scale = 0 (must be positive and finite)");
  EXPECT_NE(error_with([](WorldOptions& o) { o.lidar.beams = 1; }).find("lidar.beams"),
            std::string::npos);
  EXPECT_NE(error_with([](WorldOptions& o) {
              o.autopilot.clear_distance_m = 0.5;
            }).find("autopilot.clear_distance_m"),
            std::string::npos);
  EXPECT_NE(error_with([](WorldOptions& o) {
              o.lidar.range_sigma_m = std::nan("");
            }).find("lidar.range_sigma_m"),
            std::string::npos);

  std::vector<RobotSpec> in_wall = robots;
  in_wall[2].start = Pose2(-3.5, 2.5, 0.0);  // on the wall x = -3.5
  EXPECT_EQ(ValidateWorldOptions(WorldOptions{}, arena, in_wall).rfind("robots[2].start", 0), 0u);
  std::vector<RobotSpec> duplicate = robots;
  duplicate[2].id = 0;
  EXPECT_EQ(ValidateWorldOptions(WorldOptions{}, arena, duplicate).rfind("robots[2].id", 0), 0u);
  std::vector<RobotSpec> overlapping = robots;
  overlapping[2].start = Pose2(0.3, 0.0, 0.0);  // 0.3 m from robots[1]
  EXPECT_NE(ValidateWorldOptions(WorldOptions{}, arena, overlapping).find("overlaps robots[1]"),
            std::string::npos);
  EXPECT_EQ(ValidateWorldOptions(WorldOptions{}, arena, {}).rfind("robots", 0), 0u);

  EXPECT_THROW(WorldSim(arena, in_wall, WorldOptions{}), std::invalid_argument);
}

bool SameSightings(const SensorFrame& a, const SensorFrame& b) {
  if (a.sightings.size() != b.sightings.size()) return false;
  for (size_t i = 0; i < a.sightings.size(); ++i) {
    const PeerSighting& x = a.sightings[i];
    const PeerSighting& y = b.sightings[i];
    if (x.target_id != y.target_id || x.range_m != y.range_m || x.bearing_rad != y.bearing_rad) {
      return false;
    }
  }
  return true;
}

// A crowded random layout: walls and boxes anywhere, 40 robots at free random poses, peer
// sensing with a partial field of view and missed detections, so that the spatial index and
// the thread pool have every case to get wrong (robots just inside and outside the LiDAR and
// peer ranges, walls hiding peers, collisions between robots).
struct RandomWorld {
  Arena arena;
  std::vector<RobotSpec> robots;
  WorldOptions options;
};

RandomWorld MakeRandomWorld(uint64_t layout_seed) {
  RandomWorld world;
  world.arena.half_extent_m = 8.0;
  std::mt19937_64 rng(layout_seed);
  std::uniform_real_distribution<double> coordinate(-7.5, 7.5);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> length(0.5, 4.0);
  for (int w = 0; w < 20; ++w) {
    const Eigen::Vector2d a(coordinate(rng), coordinate(rng));
    const double heading = angle(rng);
    const Eigen::Vector2d b = a + length(rng) * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    world.arena.walls.push_back({a, b.cwiseMax(-8.0).cwiseMin(8.0)});
  }
  for (int k = 0; k < 10; ++k) world.arena.boxes.push_back({{coordinate(rng), coordinate(rng)}, 0.4});
  const std::vector<Segment> segments = world.arena.AllSegments();
  const double radius = world.options.robot_radius_m;
  while (world.robots.size() < 40) {
    const Pose2 pose(coordinate(rng), coordinate(rng), angle(rng));
    bool free = true;
    for (const Segment& s : segments) free = free && DistanceToSegment(pose.head<2>(), s) > radius + 0.05;
    for (const RobotSpec& r : world.robots) {
      free = free && (r.start.head<2>() - pose.head<2>()).norm() > 2.0 * radius + 0.05;
    }
    if (free) world.robots.push_back({static_cast<int>(world.robots.size()) + 10, pose});
  }
  world.robots[3].stationary = true;
  world.options.seed = 77;
  world.options.peer_sensor.enabled = true;
  world.options.peer_sensor.fov_rad = 1.5 * kPi;
  world.options.peer_sensor.detection_probability = 0.8;
  world.options.peer_fix.period_s = 1.0;
  return world;
}

// Steps both worlds `steps` times and expects bit-identical frames (sightings included) and
// truth; returns the sightings and blocked steps seen, so the caller can check the run
// exercised peer sensing and collisions at all.
std::pair<size_t, int64_t> ExpectSameRuns(WorldSim& a, WorldSim& b, int steps) {
  size_t sightings = 0;
  for (int k = 0; k <= steps; ++k) {
    const std::vector<SensorFrame> fa = k == 0 ? a.initial_frames() : a.Step();
    const std::vector<SensorFrame> fb = k == 0 ? b.initial_frames() : b.Step();
    EXPECT_EQ(fa.size(), fb.size());
    for (size_t i = 0; i < std::min(fa.size(), fb.size()); ++i) {
      EXPECT_TRUE(SameFrame(fa[i], fb[i]) && SameSightings(fa[i], fb[i]))
          << "step " << k << " robot " << i;
      sightings += fa[i].sightings.size();
    }
    EXPECT_EQ(a.true_poses(), b.true_poses()) << "step " << k;
    if (::testing::Test::HasFailure()) break;
  }
  int64_t blocked = 0;
  for (size_t i = 0; i < a.robots().size(); ++i) {
    EXPECT_EQ(a.blocked_steps(i), b.blocked_steps(i)) << "robot " << i;
    blocked += a.blocked_steps(i);
  }
  return {sightings, blocked};
}

TEST(WorldSim, SpatialIndexGivesTheAllPairsResult) {
  int64_t blocked_total = 0;
  for (const uint64_t layout : {3u, 1u}) {
    RandomWorld world = MakeRandomWorld(layout);
    WorldOptions all_pairs = world.options;
    all_pairs.spatial_index = false;
    WorldSim indexed(world.arena, world.robots, world.options);
    WorldSim reference(world.arena, world.robots, all_pairs);
    const auto [sightings, blocked] = ExpectSameRuns(indexed, reference, 150);
    EXPECT_GT(sightings, 100u) << "layout " << layout;
    blocked_total += blocked;
  }
  EXPECT_GT(blocked_total, 0);  // the collision checks were exercised
}

TEST(WorldSim, OneAndTwoThreadsGiveBitIdenticalFramesAndTruth) {
  RandomWorld world = MakeRandomWorld(3);
  WorldOptions two_threads = world.options;
  two_threads.threads = 2;
  WorldSim one(world.arena, world.robots, world.options);
  WorldSim two(world.arena, world.robots, two_threads);
  const auto [sightings, blocked] = ExpectSameRuns(one, two, 150);
  EXPECT_GT(sightings, 100u);
  EXPECT_GT(blocked, 0);
}

TEST(WorldSim, RejectsAThreadCountOutsideItsRange) {
  WorldOptions options;
  options.threads = 0;
  EXPECT_THROW(WorldSim(EmptyArena(), {{0, Pose2(0.0, 0.0, 0.0)}}, options),
               std::invalid_argument);
}

// The paper's 600 s trial with three robots: nobody ever ends inside a wall, a box, the boundary
// or another robot. Also reports the cost per step and how much the robots get stuck.
TEST(WorldSim, PaperArenaSixHundredSecondsStaysInFreeSpace) {
  const Arena arena = PaperArena();
  const std::vector<Segment> segments = arena.AllSegments();
  WorldOptions options;
  options.seed = 2024;
  WorldSim sim(arena, PaperRobots(arena), options);
  const double radius = options.robot_radius_m;
#if defined(__OPTIMIZE__)
  const int steps = 18750;  // 600 s at 32 ms
#else
  const int steps = 625;  // 20 s: unoptimised sanitizer builds are far too slow for 600 s
#endif
  std::vector<std::set<std::pair<int, int>>> visited_cells(3);
  double step_seconds = 0.0;
  for (int k = 0; k < steps; ++k) {
    const auto start = std::chrono::steady_clock::now();
    sim.Step();
    step_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::vector<Pose2>& poses = sim.true_poses();
    for (size_t i = 0; i < poses.size(); ++i) {
      const Eigen::Vector2d p = poses[i].head<2>();
      for (const Segment& s : segments) {
        ASSERT_GE(DistanceToSegment(p, s), radius) << "robot " << i << " step " << k + 1;
      }
      for (size_t j = i + 1; j < poses.size(); ++j) {
        ASSERT_GE((poses[j].head<2>() - p).norm(), 2.0 * radius);
      }
      visited_cells[i].insert(
          {static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y()))});
    }
  }
  EXPECT_EQ(sim.step(), steps);
  std::printf("%.0f s, 3 robots: %.1f ms total, %.3f ms per Step()\n", sim.time_s(),
              1e3 * step_seconds, 1e3 * step_seconds / steps);
  for (size_t i = 0; i < 3; ++i) {
    std::printf("robot %zu: blocked %.2f %% of steps, visited %zu of 225 1 m cells\n", i,
                100.0 * static_cast<double>(sim.blocked_steps(i)) / steps, visited_cells[i].size());
    // A robot that wedged itself for good would be blocked for most of the run.
    EXPECT_LT(sim.blocked_steps(i), steps / 20) << "robot " << i;
  }
}

}  // namespace
}  // namespace swarm::world
