#include "world/core/arena.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace swarm::world {
namespace {

ArenaParseResult Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseArenaCsv(in, "t.csv");
}

TEST(ArenaCsv, ParsesThePaperArena) {
  std::ifstream file(SWARM_PAPER_ARENA_CSV);
  const ArenaParseResult result = ParseArenaCsv(file, SWARM_PAPER_ARENA_CSV);
  ASSERT_TRUE(result.arena.has_value()) << result.error;
  EXPECT_EQ(result.error, "");
  const Arena& arena = *result.arena;
  EXPECT_EQ(arena.walls.size(), 20u);
  EXPECT_EQ(arena.boxes.size(), 4u);
  ASSERT_EQ(arena.start_poses.size(), 2u);
  EXPECT_DOUBLE_EQ(arena.half_extent_m, 7.5);
  EXPECT_DOUBLE_EQ(arena.walls[0].a.x(), -3.5);
  EXPECT_DOUBLE_EQ(arena.walls[0].b.y(), 3.32);
  EXPECT_DOUBLE_EQ(arena.boxes[1].center.x(), 5.07);
  EXPECT_DOUBLE_EQ(arena.boxes[1].side_m, 0.3);
  EXPECT_DOUBLE_EQ(arena.start_poses[1][kTheta], 1.571);
  EXPECT_EQ(arena.AllSegments().size(), 20u + 4u * 4u + 4u);
}

TEST(ArenaCsv, AcceptsCommentsBlanksSpacesCrlfAndBounds) {
  const ArenaParseResult result = Parse(
      "# header\r\n"
      "\r\n"
      "   # indented comment\n"
      "bounds, 3\n"
      " wall , -1, 0 , +1, 0\r\n"
      "box,2,2,0.5\n"
      "start,0,-1,-1.5e0\n");
  ASSERT_TRUE(result.arena.has_value()) << result.error;
  const Arena& arena = *result.arena;
  EXPECT_DOUBLE_EQ(arena.half_extent_m, 3.0);
  ASSERT_EQ(arena.walls.size(), 1u);
  EXPECT_DOUBLE_EQ(arena.walls[0].b.x(), 1.0);
  ASSERT_EQ(arena.start_poses.size(), 1u);
  EXPECT_DOUBLE_EQ(arena.start_poses[0][kTheta], -1.5);
}

TEST(ArenaCsv, AllSegmentsCloseEachBoxAndTheBoundary) {
  Arena arena;
  arena.half_extent_m = 2.0;
  arena.boxes.push_back({Eigen::Vector2d(1.0, 0.0), 0.4});
  const std::vector<Segment> segments = arena.AllSegments();
  ASSERT_EQ(segments.size(), 8u);
  for (size_t i = 0; i < segments.size(); i += 4) {
    for (size_t k = 0; k < 4; ++k) {
      // Each square is a closed loop: an edge ends where the next begins.
      EXPECT_EQ(segments[i + k].b, segments[i + (k + 1) % 4].a);
    }
  }
  EXPECT_DOUBLE_EQ(segments[0].a.x(), 0.8);
  EXPECT_DOUBLE_EQ(segments[4].a.x(), -2.0);
}

TEST(ArenaCsv, WallsMayReachThroughTheBoundaryByTheirThickness) {
  EXPECT_TRUE(Parse("wall,-7.51,0,-5,0\n").arena.has_value());
  EXPECT_FALSE(Parse("wall,-7.53,0,-5,0\n").arena.has_value());
}

struct MalformedCase {
  const char* text;
  const char* error;
};

TEST(ArenaCsv, EachMalformedInputGivesOneLineWithFileAndLine) {
  const std::vector<MalformedCase> cases = {
      {"wal,1,2,3,4\n", "t.csv:1: unknown row kind 'wal' (valid kinds: wall, box, start, bounds)"},
      {"# c\n\nwall,1,2,3\n",
       "t.csv:3: 'wall' row has 4 fields, expected 5 (format: wall,x1,y1,x2,y2)"},
      {"wall,0,0,1,1\nbox,1,2\n",
       "t.csv:2: 'box' row has 3 fields, expected 4 (format: box,cx,cy,side)"},
      {"start,1,2,3,4\n",
       "t.csv:1: 'start' row has 5 fields, expected 4 (format: start,x,y,yaw_rad)"},
      {"box,1,abc,0.3\n",
       "t.csv:1: 'box' column 'cy' is not a number: 'abc' (expected a finite decimal number in "
       "metres)"},
      {"wall,1,2,,4\n",
       "t.csv:1: 'wall' column 'x2' is not a number: '' (expected a finite decimal number in "
       "metres)"},
      {"wall,1,2m,3,4\n",
       "t.csv:1: 'wall' column 'y1' is not a number: '2m' (expected a finite decimal number in "
       "metres)"},
      {"start,1,2,nan\n",
       "t.csv:1: 'start' column 'yaw_rad' is not finite: 'nan' (expected a finite decimal number "
       "in metres, yaw in radians)"},
      {"box,inf,0,1\n",
       "t.csv:1: 'box' column 'cx' is not finite: 'inf' (expected a finite decimal number in "
       "metres)"},
      {"box,1e999,0,1\n",
       "t.csv:1: 'box' column 'cx' is out of range: '1e999' (expected a finite decimal number in "
       "metres)"},
      {"wall,1,1,1,1\n", "t.csv:1: wall has zero length (give two distinct end points)"},
      {"box,0,0,-0.3\n",
       "t.csv:1: box side must be positive, got -0.3 (side is the full edge length in metres)"},
      {"box,0,0,0\n",
       "t.csv:1: box side must be positive, got 0 (side is the full edge length in metres)"},
      {"start,8,0,0\n",
       "t.csv:1: start point (8, 0) is outside the arena bounds [-7.5, 7.5]^2 (move it inside, "
       "or enlarge the arena with a 'bounds,half_extent' row)"},
      {"wall,0,0,1,0\nbox,7.4,0,0.3\n",
       "t.csv:2: box (7.4, 0) does not fit inside the arena bounds [-7.5, 7.5]^2 (move it "
       "inside, or enlarge the arena with a 'bounds,half_extent' row)"},
      {"start,3,0,0\nbounds,2\n",
       "t.csv:1: start point (3, 0) is outside the arena bounds [-2, 2]^2 (move it inside, or "
       "enlarge the arena with a 'bounds,half_extent' row)"},
      {"wall,0,-9,0,1\n",
       "t.csv:1: wall end point (0, -9) is outside the arena bounds [-7.5, 7.5]^2 (move it "
       "inside, or enlarge the arena with a 'bounds,half_extent' row)"},
      {"bounds,0\n",
       "t.csv:1: bounds half_extent must be positive, got 0 (the arena is the square "
       "[-half_extent, half_extent]^2)"},
      {"bounds,5\nbounds,6\n", "t.csv:2: second 'bounds' row (the first is on line 1; keep one)"},
      {"\x01\x02,1\n", "t.csv:1: unknown row kind '\?\?' (valid kinds: wall, box, start, bounds)"},
  };
  for (const MalformedCase& c : cases) {
    SCOPED_TRACE(c.text);
    const ArenaParseResult result = Parse(c.text);
    EXPECT_FALSE(result.arena.has_value());
    EXPECT_EQ(result.error, c.error);
  }
}

// Garbage must give either an arena or one error line naming the input: never a crash.
TEST(ArenaCsv, RandomGarbageNeverCrashes) {
  const std::string alphabet = "wallboxstartbounds,.-+0123456789eEnaif# \t\r\x7f\xff";
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<size_t> pick(0, alphabet.size() - 1);
  std::uniform_int_distribution<int> length(0, 40);
  for (int trial = 0; trial < 2000; ++trial) {
    std::string text;
    for (int line = 0; line < 3; ++line) {
      const int n = length(rng);
      for (int i = 0; i < n; ++i) text += alphabet[pick(rng)];
      text += '\n';
    }
    const ArenaParseResult result = Parse(text);
    EXPECT_NE(result.arena.has_value(), !result.error.empty());
    if (!result.error.empty()) {
      EXPECT_EQ(result.error.rfind("t.csv:", 0), 0u);
      EXPECT_EQ(result.error.find('\n'), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace swarm::world
