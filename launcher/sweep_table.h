#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "launcher/sweep.h"

namespace swarm::launcher {

// What one sweep cell measured (means over the non-anchor robots).
struct SweepResult {
  SweepCell cell;
  bool ok = false;             // the cell's summary was there and had its mode
  double mean_rmse_m = 0.0;
  double worst_peak_m = 0.0;
  double nees_mean = 0.0;
  int64_t sent = 0, dropped = 0, late_fused = 0, too_old = 0;
};

// The grid as Markdown: mean RMSE by latency (rows) and loss (columns), then the burst row,
// the late policies and the baselines.
std::string FormatSweepMarkdown(const std::vector<SweepResult>& results);

// DIR/sweep.csv (one line per cell), DIR/sweep.md, DIR/sweep.svg (RMSE against loss, a line
// per latency, the baselines dashed). "" or an error line.
std::string WriteSweepOutputs(const std::string& directory, const std::vector<SweepResult>& results);

}  // namespace swarm::launcher
