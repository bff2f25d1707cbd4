#include "world/core/grid_index.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace swarm::world {
namespace {

bool Overlaps(const GridIndex::Item& item, const Eigen::Vector2d& min, const Eigen::Vector2d& max) {
  return (item.min.array() <= max.array()).all() && (min.array() <= item.max.array()).all();
}

TEST(GridIndex, QueryFindsEveryOverlappingBoxOnceInAscendingOrder) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> coordinate(-10.5, 10.5);  // some reach outside
  std::uniform_real_distribution<double> size(0.0, 3.0);
  std::vector<GridIndex::Item> items;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector2d min(coordinate(rng), coordinate(rng));
    const Eigen::Vector2d extent(size(rng), i % 3 == 0 ? 0.0 : size(rng));  // points, lines too
    items.push_back({i, min, min + extent});
  }
  GridIndex grid(10.0, 1.5);
  grid.Build(items);
  std::vector<int> found;
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector2d min(coordinate(rng), coordinate(rng));
    const Eigen::Vector2d max = min + Eigen::Vector2d(size(rng), size(rng));
    grid.Query(min, max, &found);
    ASSERT_TRUE(std::is_sorted(found.begin(), found.end()));
    ASSERT_EQ(std::adjacent_find(found.begin(), found.end()), found.end());
    for (const GridIndex::Item& item : items) {
      if (Overlaps(item, min, max)) {
        ASSERT_TRUE(std::binary_search(found.begin(), found.end(), item.index))
            << "query " << q << " misses item " << item.index;
      }
    }
  }
}

TEST(GridIndex, FarItemsAreNotReturnedAndRebuildReplacesTheContents) {
  GridIndex grid(10.0, 2.0);
  grid.Build({{0, {-9.0, -9.0}, {-9.0, -9.0}}, {1, {9.0, 9.0}, {9.0, 9.0}}});
  std::vector<int> found;
  grid.Query({8.0, 8.0}, {9.5, 9.5}, &found);
  EXPECT_EQ(found, std::vector<int>{1});
  grid.Build({{7, {-9.0, -9.0}, {9.0, -9.0}}});  // one item spanning a row of cells
  grid.Query({8.0, 8.0}, {9.5, 9.5}, &found);
  EXPECT_TRUE(found.empty());
  grid.Query({0.0, -9.5}, {0.1, -8.5}, &found);
  EXPECT_EQ(found, std::vector<int>{7});
}

}  // namespace
}  // namespace swarm::world
