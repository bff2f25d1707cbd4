#pragma once

#include <Eigen/Core>
#include <vector>

namespace swarm::world {

// A uniform grid over the square [-half_extent_m, half_extent_m]^2 (world frame, metres) that
// maps axis-aligned boxes to the items whose boxes overlap them. Items are indices the caller
// chooses (a segment's or a robot's position in its own vector). Boxes reaching outside the
// square are clamped to the border cells, so an item just outside (a wall's end point) is
// still found. Build() replaces the contents; queries are const and may run concurrently.
class GridIndex {
 public:
  struct Item {
    int index;
    Eigen::Vector2d min;  // box corners, min <= max per axis
    Eigen::Vector2d max;
  };

  // Precondition: half_extent_m > 0 and cell_m > 0 (both finite).
  GridIndex(double half_extent_m, double cell_m);

  void Build(const std::vector<Item>& items);

  // Replaces `out` with the indices of every item whose box overlaps a cell that the box
  // [min, max] overlaps: a superset of the items overlapping the box itself, ascending,
  // without duplicates.
  void Query(const Eigen::Vector2d& min, const Eigen::Vector2d& max, std::vector<int>* out) const;

 private:
  int CellOf(double coordinate) const;

  double origin_m_;  // the square's lower corner, per axis
  double cell_m_;
  int cells_per_side_;
  // Compressed rows: the items of cell c are entries_[starts_[c] .. starts_[c + 1]).
  std::vector<int> starts_;
  std::vector<int> entries_;
};

}  // namespace swarm::world
