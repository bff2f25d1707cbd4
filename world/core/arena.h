#pragma once

#include <Eigen/Core>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry/diff_drive.h"

namespace swarm::world {

// All coordinates are in the world frame: metres, x right, y up, origin at the arena centre.

// A wall as a line segment of zero thickness from `a` to `b`.
struct Segment {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
};

// An axis-aligned square obstacle; `side_m` is the full edge length (> 0).
struct Box {
  Eigen::Vector2d center;
  double side_m;
};

struct Arena {
  // The outer boundary is the square [-half_extent_m, half_extent_m]^2.
  double half_extent_m = 7.5;
  std::vector<Segment> walls;  // interior walls, in file order
  std::vector<Box> boxes;
  std::vector<Pose2> start_poses;  // yaw in rad, CCW from +x

  // Everything a robot or a beam can hit: the walls, four edges per box and the four edges of
  // the outer boundary.
  std::vector<Segment> AllSegments() const;
};

struct ArenaParseResult {
  std::optional<Arena> arena;  // set exactly when `error` is empty
  // One line, "<name>:<line>: <what is wrong> (<hint>)", for the first problem found.
  std::string error;
};

// Parses the arena CSV format:
//   # comment           (lines whose first non-blank character is '#'; blank lines are skipped)
//   bounds,half_extent  (optional, at most once; default 7.5 m)
//   wall,x1,y1,x2,y2
//   box,cx,cy,side
//   start,x,y,yaw_rad
// Wall end points may lie up to kWallBoundsSlack_m outside the bounds (Webots walls reach into
// the boundary by their thickness); boxes and starts must lie inside. `name` only labels errors.
ArenaParseResult ParseArenaCsv(std::istream& in, const std::string& name);

inline constexpr double kWallBoundsSlack_m = 0.02;

}  // namespace swarm::world
