#include "world/core/grid_index.h"

#include <algorithm>
#include <cmath>

namespace swarm::world {

GridIndex::GridIndex(double half_extent_m, double cell_m)
    : origin_m_(-half_extent_m),
      cell_m_(cell_m),
      cells_per_side_(std::max(1, static_cast<int>(std::ceil(2.0 * half_extent_m / cell_m)))) {
  starts_.assign(static_cast<size_t>(cells_per_side_) * cells_per_side_ + 1, 0);
}

int GridIndex::CellOf(double coordinate) const {
  const double cell = std::floor((coordinate - origin_m_) / cell_m_);
  if (!(cell > 0.0)) return 0;  // also NaN
  return static_cast<int>(std::min(cell, static_cast<double>(cells_per_side_ - 1)));
}

void GridIndex::Build(const std::vector<Item>& items) {
  const size_t cells = static_cast<size_t>(cells_per_side_) * cells_per_side_;
  std::fill(starts_.begin(), starts_.end(), 0);
  // Two passes (count, then fill) keep every cell's items in one contiguous block.
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      for (size_t c = 0; c < cells; ++c) starts_[c + 1] += starts_[c];
      entries_.assign(static_cast<size_t>(starts_[cells]), 0);
      fill.assign(starts_.begin(), starts_.end() - 1);
    }
    for (const Item& item : items) {
      const int x0 = CellOf(item.min.x());
      const int x1 = CellOf(item.max.x());
      const int y0 = CellOf(item.min.y());
      const int y1 = CellOf(item.max.y());
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const size_t cell = static_cast<size_t>(y) * cells_per_side_ + x;
          if (pass == 0) {
            ++starts_[cell + 1];
          } else {
            entries_[static_cast<size_t>(fill[cell]++)] = item.index;
          }
        }
      }
    }
  }
}

void GridIndex::Query(const Eigen::Vector2d& min, const Eigen::Vector2d& max,
                      std::vector<int>* out) const {
  out->clear();
  const int x0 = CellOf(min.x());
  const int x1 = CellOf(max.x());
  const int y0 = CellOf(min.y());
  const int y1 = CellOf(max.y());
  for (int y = y0; y <= y1; ++y) {
    const size_t row = static_cast<size_t>(y) * cells_per_side_;
    out->insert(out->end(), entries_.begin() + starts_[row + x0],
                entries_.begin() + starts_[row + x1 + 1]);
  }
  std::sort(out->begin(), out->end());
  out->erase(std::unique(out->begin(), out->end()), out->end());
}

}  // namespace swarm::world
