// One world step (motion, collisions, every robot's LiDAR, IMU and peer sensor) for N = 6, 24
// and 100 robots with the swarm scenario's sensors, on the WorldSim alone (no DDS). The arena is
// the paper's, tiled k x k with k = round(sqrt(N / 6)) so the robot density stays near the
// swarm scenario's six per 15 m x 15 m; robots start at seeded random free poses. Arguments:
// robots, the world's thread count, and index (1: the spatial grid, 0: every robot against
// every wall and robot, the all-pairs reference with the same output). CPU time is the whole
// process's (all threads); on a loaded machine the wall time says little.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/config/scenario_loader.h"
#include "world/core/arena.h"
#include "world/core/ray_cast.h"
#include "world/core/world_sim.h"
#include "world/scenario_options.h"

namespace swarm::world {
namespace {

const std::string kSourceDir = SWARM_SOURCE_DIR;

Arena TiledPaperArena(int tiles_per_side) {
  std::ifstream in(kSourceDir + "/scenarios/paper_arena.csv");
  const ArenaParseResult parsed = ParseArenaCsv(in, "paper_arena.csv");
  if (!parsed.arena) throw std::runtime_error(parsed.error);
  const Arena& tile = *parsed.arena;
  const double side = 2.0 * tile.half_extent_m;
  Arena arena;
  arena.half_extent_m = tile.half_extent_m * tiles_per_side;
  for (int row = 0; row < tiles_per_side; ++row) {
    for (int column = 0; column < tiles_per_side; ++column) {
      const Eigen::Vector2d offset(-arena.half_extent_m + (column + 0.5) * side,
                                   -arena.half_extent_m + (row + 0.5) * side);
      for (const Segment& wall : tile.walls) arena.walls.push_back({wall.a + offset, wall.b + offset});
      for (const Box& box : tile.boxes) arena.boxes.push_back({box.center + offset, box.side_m});
    }
  }
  return arena;
}

// Seeded rejection sampling of start poses at least 0.3 m clear of every wall and robot.
std::vector<RobotSpec> RandomRobots(const Arena& arena, int count, double radius) {
  std::mt19937_64 rng(12345);
  const double margin = radius + 0.3;
  std::uniform_real_distribution<double> coordinate(-arena.half_extent_m + margin,
                                                    arena.half_extent_m - margin);
  std::uniform_real_distribution<double> heading(-3.14159, 3.14159);
  const std::vector<Segment> segments = arena.AllSegments();
  std::vector<RobotSpec> robots;
  for (int attempt = 0; static_cast<int>(robots.size()) < count; ++attempt) {
    if (attempt > 100000) throw std::runtime_error("no room for the robots");
    const Pose2 pose(coordinate(rng), coordinate(rng), heading(rng));
    bool free = true;
    for (const Segment& s : segments) free = free && DistanceToSegment(pose.head<2>(), s) > margin;
    for (const RobotSpec& r : robots) {
      free = free && (r.start.head<2>() - pose.head<2>()).norm() > 2.0 * radius + 0.3;
    }
    if (free) robots.push_back({static_cast<int>(robots.size()) + 1, pose});
  }
  robots.front().stationary = true;
  return robots;
}

WorldOptions SwarmOptions() {
  const auto loaded = config::LoadScenario(kSourceDir + "/scenarios/swarm.pbtxt");
  if (!loaded.scenario) throw std::runtime_error(loaded.error);
  return WorldOptionsFromScenario(*loaded.scenario);
}

void BM_WorldStep(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  WorldOptions options = SwarmOptions();
  options.threads = static_cast<int>(state.range(1));
  options.spatial_index = state.range(2) != 0;
  const int tiles = std::max(1, static_cast<int>(std::lround(std::sqrt(robots / 6.0))));
  const Arena arena = TiledPaperArena(tiles);
  WorldSim sim(arena, RandomRobots(arena, robots, options.robot_radius_m), options);
  size_t sightings = 0;
  for (auto _ : state) {
    const std::vector<SensorFrame> frames = sim.Step();
    for (const SensorFrame& frame : frames) sightings += frame.sightings.size();
    benchmark::DoNotOptimize(frames.data());
  }
  state.counters["robots"] = robots;
  state.counters["segments"] = static_cast<double>(arena.AllSegments().size());
  state.counters["sightings_per_robot"] =
      static_cast<double>(sightings) / static_cast<double>(state.iterations() * robots);
}
BENCHMARK(BM_WorldStep)
    ->ArgNames({"robots", "threads", "index"})
    ->ArgsProduct({{6, 24, 100}, {1, 2}, {0, 1}})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace swarm::world

BENCHMARK_MAIN();
