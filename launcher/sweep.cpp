#include "launcher/sweep.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "common/process/exit_codes.h"
#include "common/process/stop_signal.h"
#include "launcher/process_group.h"
#include "launcher/sweep_table.h"

namespace swarm::launcher {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string Format(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

std::vector<std::string> RunArgs(const SweepOptions& options, const SweepCell& cell) {
  std::vector<std::string> args = {"run", "--scenario", options.scenario, "--mode", ModeName(cell.mode),
                                   "--out", options.out_dir + "/cells/" + cell.name,
                                   "--quiet", "--no-record"};
  if (options.duration_s > 0.0) {
    args.insert(args.end(), {"--duration", Format(options.duration_s)});
  }
  if (cell.row != "baseline") {
    args.insert(args.end(), {"--loss", Format(cell.loss), "--latency-ms", Format(cell.latency_ms),
                             "--burst-length", Format(cell.burst_length), "--late-policy",
                             cell.late_policy});
  }
  return args;
}

// Mean over the non-anchor robots of the cell's summary; NaN when it has none.
SweepResult ReadResult(const SweepOptions& options, const SweepCell& cell) {
  SweepResult result;
  result.cell = cell;
  std::ifstream in(options.out_dir + "/cells/" + cell.name + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  const char* mode = ModeName(cell.mode);
  if (summary.is_discarded() || !summary["modes"].contains(mode)) return result;
  const nlohmann::json& entry = summary["modes"][mode];
  double rmse = 0.0, peak = 0.0;
  int n = 0;
  for (const auto& [id, robot] : entry["robots"].items()) {
    if (robot.value("anchor", false) || !robot["rmse_m"].is_number()) continue;
    rmse += robot["rmse_m"].get<double>();
    peak = std::max(peak, robot["peak_m"].get<double>());
    ++n;
  }
  if (n == 0) return result;
  result.ok = true;
  result.mean_rmse_m = rmse / n;
  result.worst_peak_m = peak;
  result.nees_mean = entry["nees_mean"].is_number() ? entry["nees_mean"].get<double>() : NAN;
  if (entry.contains("comms")) {
    const nlohmann::json& comms = entry["comms"];
    result.sent = comms.value("sent", int64_t{0});
    result.dropped = comms.value("dropped", int64_t{0});
    result.late_fused = comms.value("late_fused", int64_t{0});
    result.too_old = comms.value("too_old", int64_t{0});
  }
  return result;
}

// Reads every cell's summary and writes sweep.csv, sweep.md and sweep.svg; prints the table.
// False (the error printed) when the outputs cannot be written.
bool CollectResults(const SweepOptions& options, const std::vector<SweepCell>& cells) {
  std::vector<SweepResult> results;
  for (const SweepCell& cell : cells) results.push_back(ReadResult(options, cell));
  if (const std::string write_error = WriteSweepOutputs(options.out_dir, results);
      !write_error.empty()) {
    std::fprintf(stderr, "swarm sweep: %s\n", write_error.c_str());
    return false;
  }
  std::printf("%s\nswarm sweep: %s/sweep.csv, sweep.md, sweep.svg\n",
              FormatSweepMarkdown(results).c_str(), options.out_dir.c_str());
  return true;
}

}  // namespace

std::vector<SweepCell> DefaultSweepCells(Mode mode) {
  std::vector<SweepCell> cells;
  const auto name = [](const std::string& row, double loss, double latency, double burst,
                       const std::string& policy) {
    char text[96];
    std::snprintf(text, sizeof(text), "%s-loss%03d-lat%04d-burst%02d-%s", row.c_str(),
                  static_cast<int>(std::lround(loss * 100)), static_cast<int>(latency),
                  static_cast<int>(burst), policy.c_str());
    return std::string(text);
  };
  for (const double latency : {0.0, 100.0, 500.0, 2000.0}) {
    for (const double loss : {0.0, 0.25, 0.5, 0.75, 0.9, 1.0}) {
      cells.push_back({name("grid", loss, latency, 1, "replay"), mode, loss, latency, 1.0,
                       "replay", "grid"});
    }
  }
  for (const double loss : {0.25, 0.5, 0.75}) {  // the same long-run loss, in bursts of 10
    cells.push_back({name("burst", loss, 100, 10, "replay"), mode, loss, 100.0, 10.0, "replay",
                     "burst"});
  }
  for (const std::string policy : {"as-current", "drop"}) {
    cells.push_back({name("late", 0.0, 500, 1, policy), mode, 0.0, 500.0, 1.0, policy,
                     "late-policy"});
  }
  cells.push_back({"baseline-imu", Mode::kImu, 0, 0, 1, "replay", "baseline"});
  cells.push_back({"baseline-centralized", Mode::kCentralized, 0, 0, 1, "replay", "baseline"});
  return cells;
}

int RunSweep(const SweepOptions& options, const std::vector<SweepCell>& cells) {
  std::error_code error;
  fs::create_directories(options.out_dir + "/cells", error);
  if (error) {
    std::fprintf(stderr, "swarm sweep: %s: cannot create: %s\n", options.out_dir.c_str(),
                 error.message().c_str());
    return kExitRuntimeError;
  }
  struct Running {
    size_t index;
    std::unique_ptr<ProcessGroup> group;
    Clock::time_point started;
  };
  std::vector<Running> running;
  size_t next = 0, done = 0, failed = 0;
  const auto start = Clock::now();
  const bool tty = isatty(STDOUT_FILENO) != 0;
  while (done < cells.size()) {
    if (StopRequested()) {
      for (Running& r : running) r.group->StopAll(std::chrono::seconds(5));
      std::fprintf(stderr, "\nswarm sweep: interrupted after %zu of %zu cells\n", done, cells.size());
      return kExitInterrupted;
    }
    while (next < cells.size() && static_cast<int>(running.size()) < std::max(1, options.jobs)) {
      const SweepCell& cell = cells[next];
      if (options.resume &&
          fs::exists(options.out_dir + "/cells/" + cell.name + "/summary.json")) {
        ++next;
        ++done;
        continue;
      }
      auto group = std::make_unique<ProcessGroup>();
      const std::string spawn_error = group->Spawn(
          {cell.name, options.swarm_binary, RunArgs(options, cell),
           options.out_dir + "/cells/" + cell.name + ".log", false});
      if (!spawn_error.empty()) {
        std::fprintf(stderr, "swarm sweep: %s\n", spawn_error.c_str());
        return kExitRuntimeError;
      }
      running.push_back({next, std::move(group), Clock::now()});
      ++next;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    for (auto it = running.begin(); it != running.end();) {
      const double age_s = std::chrono::duration<double>(Clock::now() - it->started).count();
      std::vector<ChildExit> exits = it->group->Reap();
      if (exits.empty() && age_s > options.cell_timeout_s) {
        exits = it->group->StopAll(std::chrono::seconds(5));
        std::fprintf(stderr, "\nswarm sweep: %s timed out after %.0f s\n",
                     cells[it->index].name.c_str(), age_s);
      }
      if (exits.empty()) {
        ++it;
        continue;
      }
      const bool ok = !exits[0].signaled && exits[0].exit_code == 0;
      if (!ok) {
        ++failed;
        std::fprintf(stderr, "\nswarm sweep: %s: %s (log: %s/cells/%s.log)\n",
                     cells[it->index].name.c_str(), exits[0].Describe().c_str(),
                     options.out_dir.c_str(), cells[it->index].name.c_str());
      }
      ++done;
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      // One line rewritten in place on a terminal; a line per cell in a log.
      std::printf("%sswarm sweep: %zu/%zu cells done, %zu failed, %.0f s elapsed%s",
                  tty ? "\r" : "", done, cells.size(), failed, elapsed, tty ? "   " : "\n");
      std::fflush(stdout);
      it = running.erase(it);
    }
  }
  if (tty) std::printf("\n");
  if (!CollectResults(options, cells)) return kExitRuntimeError;
  return failed == 0 ? kExitOk : kExitRuntimeError;
}

}  // namespace swarm::launcher
