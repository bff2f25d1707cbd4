#pragma once

#include <string>
#include <vector>

#include "common/config/mode.h"

namespace swarm::launcher {

// One point of the comms sweep: a `swarm run` of one mode with these faults.
struct SweepCell {
  std::string name;            // folder name under DIR/cells
  Mode mode = Mode::kGreedyCi;
  double loss = 0.0;
  double latency_ms = 0.0;
  double burst_length = 1.0;   // > 1: Gilbert-Elliott bursts
  std::string late_policy = "replay";
  std::string row;             // "grid", "burst", "late-policy" or "baseline"
};

struct SweepOptions {
  std::string scenario = "swarm";
  std::string out_dir;
  std::string mode = "greedy-ci";
  double duration_s = 0.0;     // 0: the scenario's
  int jobs = 2;
  std::string swarm_binary;    // this executable
  double cell_timeout_s = 3600.0;
  bool resume = false;         // keep cells that already have a summary.json
};

// The grid: loss {0, .25, .5, .75, .9, 1} x latency {0, 100, 500, 2000} ms, a burst
// row, the late policies at 500 ms, and imu-only and centralized baselines.
std::vector<SweepCell> DefaultSweepCells(Mode mode);

// Runs every cell (`jobs` at a time, each its own `swarm run` in its own process group) and
// writes DIR/sweep.csv, sweep.md and sweep.svg. Returns the exit code.
int RunSweep(const SweepOptions& options, const std::vector<SweepCell>& cells);

}  // namespace swarm::launcher
