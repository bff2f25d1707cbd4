#include "agent/core/estimation/stacked_update.h"

#include <algorithm>

namespace swarm::estimation {

StackedUpdate StackRows(const std::vector<LinearizedRows>& rows) {
  Eigen::Index dimension = 0;
  for (const LinearizedRows& item : rows) dimension += item.nu.size();
  const bool has_shared = std::any_of(rows.begin(), rows.end(), [](const LinearizedRows& item) {
    return item.R_shared.size() > 0 || item.source != nullptr;
  });

  StackedUpdate update;
  update.nu.resize(dimension);
  update.H.resize(dimension, rows.front().H.cols());
  update.R = Eigen::MatrixXd::Zero(dimension, dimension);
  if (has_shared) update.R_shared = Eigen::MatrixXd::Zero(dimension, dimension);
  update.measurements = static_cast<int>(rows.size());

  Eigen::Index row = 0;
  for (const LinearizedRows& a : rows) {
    const Eigen::Index m = a.nu.size();
    update.nu.segment(row, m) = a.nu;
    update.H.middleRows(row, m) = a.H;
    if (a.R_shared.size() == 0) {
      update.R.block(row, row, m, m) = *a.R;
    } else {
      update.R.block(row, row, m, m) = *a.R - a.R_shared;
      update.R_shared.block(row, row, m, m) = a.R_shared;
    }
    if (a.source != nullptr) {
      // One peer estimate reached by two routes: their shared errors are one error.
      Eigen::Index column = 0;
      for (const LinearizedRows& b : rows) {
        if (&a != &b && b.source != nullptr && SameSharedSource(*a.source, *b.source)) {
          update.R_shared.block(row, column, m, b.nu.size()) =
              a.source->jacobian * a.source->covariance * b.source->jacobian.transpose();
        }
        column += b.nu.size();
      }
    }
    row += m;
  }
  return update;
}

}  // namespace swarm::estimation
