// swarm: the launcher. `swarm run` spawns world + N agents + monitor per mode and prints the
// comparison table; see README.md.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>
#include <nlohmann/json.hpp>

#include "common/config/scenario_loader.h"
#include "common/process/exit_codes.h"
#include "common/process/flags.h"
#include "common/process/stop_signal.h"
#include "launcher/report.h"
#include "launcher/scenario_resolver.h"
#include "launcher/summary.h"
#include "launcher/sweep.h"
#include "launcher/trial_runner.h"

namespace {

namespace fs = std::filesystem;
using swarm::launcher::Verbosity;

constexpr const char* kUsage =
    "usage: swarm <command> [flags]\n"
    "commands:\n"
    "  run    run a scenario's modes one after another and print the comparison table\n"
    "  sweep  run the comms grid (loss x latency, bursts, late policies) and tabulate it\n"
    "run 'swarm run --help' or 'swarm sweep --help' for their flags\n";

std::string DefaultOutDir(const std::string& scenario) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", std::localtime(&now));
  return "runs/" + scenario + "-" + stamp;
}

std::string BinDir() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  return error ? "." : exe.parent_path().string();
}

// Creates the run folder and writes the resolved scenario into it (every process reads that
// copy); prints the run's banner. Returns the copy's absolute path, or "" (error printed).
std::string StartRunFolder(const swarm::config::Scenario& scenario, const std::string& out_dir,
                           Verbosity verbosity) {
  std::error_code fs_error;
  fs::create_directories(out_dir, fs_error);
  if (fs_error) {
    std::fprintf(stderr, "swarm: %s: cannot create run folder: %s\n", out_dir.c_str(),
                 fs_error.message().c_str());
    return "";
  }
  const std::string scenario_file = fs::absolute(out_dir + "/scenario.pbtxt").string();
  if (const std::string error = swarm::config::WriteScenario(scenario, scenario_file); !error.empty()) {
    std::fprintf(stderr, "swarm: %s\n", error.c_str());
    return "";
  }
  if (verbosity != Verbosity::kQuiet) {
    std::printf("swarm: scenario '%s', %d robots, %.0f s, seed %llu, run folder %s\n",
                scenario.name().c_str(), scenario.robot_size(), scenario.duration_s(),
                static_cast<unsigned long long>(scenario.seed()), out_dir.c_str());
  }
  return scenario_file;
}

// A finished mode's metrics.json with its comms.json (greedy modes have peers to hear; others
// send nothing) as "comms"; nothing (error printed) when metrics.json is missing or malformed.
std::optional<nlohmann::ordered_json> ReadModeMetrics(const std::string& mode_dir) {
  std::ifstream in(mode_dir + "/metrics.json");
  nlohmann::ordered_json mode_metrics = nlohmann::ordered_json::parse(in, nullptr, false);
  if (mode_metrics.is_discarded()) {
    std::fprintf(stderr, "swarm: %s/metrics.json missing or malformed\n", mode_dir.c_str());
    return std::nullopt;
  }
  std::ifstream comms_in(mode_dir + "/comms.json");
  if (comms_in) {
    nlohmann::ordered_json comms = nlohmann::ordered_json::parse(comms_in, nullptr, false);
    if (!comms.is_discarded()) mode_metrics["comms"] = std::move(comms);
  }
  return mode_metrics;
}

// Runs the scenario's modes one after another, each in <out_dir>/<mode>, from `shared` (the
// options all trials have in common), and collects their metrics. Stops at the first failing
// trial and returns its exit code (error printed); 0 when all finished.
int RunModes(const swarm::config::Scenario& scenario, const std::string& out_dir,
             const swarm::launcher::TrialOptions& shared, std::vector<nlohmann::ordered_json>* metrics) {
  std::error_code fs_error;
  for (const std::string& trial_mode : scenario.mode()) {
    swarm::launcher::TrialOptions trial = shared;
    trial.mode = *swarm::ParseMode(trial_mode);  // the loader accepted every name
    trial.mode_label = trial_mode;
    trial.mode_dir = fs::absolute(out_dir + "/" + trial_mode).string();
    trial.run_id = "swarm-" + std::to_string(getpid()) + "-" + trial_mode;
    fs::create_directories(trial.mode_dir + "/logs", fs_error);
    const auto result = swarm::launcher::RunTrial(scenario, trial);
    if (result.exit_code != 0) {
      std::fprintf(stderr, "swarm: %s\n", result.error.c_str());
      return result.exit_code;
    }
    std::optional<nlohmann::ordered_json> mode_metrics = ReadModeMetrics(trial.mode_dir);
    if (!mode_metrics) return swarm::kExitRuntimeError;
    metrics->push_back(std::move(*mode_metrics));
  }
  return 0;
}

// Writes summary.json and report.html (a report failure is printed, not fatal) and prints the
// comparison table.
void FinishRun(const swarm::config::Scenario& scenario, const std::string& out_dir,
               const std::vector<nlohmann::ordered_json>& metrics, double wall_s,
               Verbosity verbosity) {
  const nlohmann::ordered_json summary = swarm::launcher::BuildSummary(
      scenario.name(), scenario.seed(), scenario.duration_s(), wall_s, metrics);
  std::ofstream(out_dir + "/summary.json") << summary.dump(2) << "\n";
  if (const std::string error = swarm::launcher::WriteReport(out_dir, summary, scenario);
      !error.empty()) {
    std::fprintf(stderr, "swarm: report: %s\n", error.c_str());
  }
  std::printf("\n%s", swarm::launcher::FormatTable(summary).c_str());
  if (verbosity != Verbosity::kQuiet) {
    std::printf("\nresults in %s (report.html, summary.json, <mode>/recording.mcap, <mode>/errors.csv, "
                "<mode>/map_robot_<id>.png); "
                "%.1f s wall in all\n", out_dir.c_str(), wall_s);
  }
}

int Run(int argc, char** argv) {
  std::string scenario_name = "paper", mode = "all", out_dir, dds_config;
  std::string agent_binary, agent_wrapper;  // the cross test's emulated agent (deploy/)
  int robots = 0;
  double duration_s = 0.0, rate = 1.0;
  uint64_t seed = 0;
  bool realtime = false, quiet = false, verbose = false;
  swarm::FlagSet flags("swarm run", "Runs a scenario's modes and prints the comparison table.");
  flags.Add("--scenario", &scenario_name, "shipped scenario name or a scenario file");
  flags.Add("--mode", &mode,
            "one mode (odometry, imu, landmarks, greedy, greedy-naive, greedy-ci, centralized) or "
            "all (the scenario's list)");
  flags.Add("--robots", &robots, "number of robots (extra ones get free start poses); 0: as in the scenario");
  flags.Add("--duration", &duration_s, "simulated seconds; 0: as in the scenario");
  flags.Add("--seed", &seed, "experiment seed; 0: as in the scenario");
  flags.Add("--out", &out_dir, "run folder; empty: runs/<scenario>-<time>");
  flags.Add("--realtime", &realtime, "pace the world to the wall clock instead of lockstep");
  flags.Add("--rate", &rate, "real-time rate factor (with --realtime)");
  flags.Add("--dds-config", &dds_config, "Cyclone DDS config file; empty: built-in loopback");
  flags.Add("--agent-binary", &agent_binary, "agent executable; empty: the one beside swarm");
  flags.Add("--agent-wrapper", &agent_wrapper, "command that runs the agent, by path (e.g. \"/usr/bin/qemu-aarch64\")");
  double loss = 0.0, latency_ms = 0.0, jitter_ms = 0.0, burst_length = 1.0;
  flags.Add("--loss", &loss, "fraction of peer messages lost on every link (overrides the scenario)");
  flags.Add("--latency-ms", &latency_ms, "peer message latency on every link, ms");
  flags.Add("--jitter-ms", &jitter_ms, "peer message latency jitter (uniform +-), ms");
  flags.Add("--burst-length", &burst_length, "mean loss burst in messages (> 1: Gilbert-Elliott)");
  std::string late_policy;
  flags.Add("--late-policy", &late_policy, "late peer measurements: replay | as-current | drop (default: the scenario's, replay)");
  std::string dataset;
  flags.Add("--dataset", &dataset, "a replay scenario's dataset folder (e.g. the unpacked MRCLAM_Dataset6)");
  bool no_record = false;
  flags.Add("--no-record", &no_record, "do not write <mode>/recording.mcap (MCAP for Foxglove)");
  flags.Add("--quiet", &quiet, "print only the table and errors");
  flags.Add("--verbose", &verbose, "also print every process's exit");
  if (const auto exit_code = flags.ParseOrExitCode(argc, argv, 2)) return *exit_code;
  swarm::launcher::ScenarioOverrides overrides;
  if (flags.WasSet("--robots")) overrides.robots = robots;
  if (flags.WasSet("--duration")) overrides.duration_s = duration_s;
  if (flags.WasSet("--seed")) overrides.seed = seed;
  if (flags.WasSet("--rate")) overrides.rate = rate;
  if (flags.WasSet("--loss")) overrides.loss = loss;
  if (flags.WasSet("--latency-ms")) overrides.latency_ms = latency_ms;
  if (flags.WasSet("--jitter-ms")) overrides.jitter_ms = jitter_ms;
  if (flags.WasSet("--burst-length")) overrides.burst_length = burst_length;
  if (!late_policy.empty()) overrides.late_policy = late_policy;
  if (!dataset.empty()) overrides.dataset = dataset;
  overrides.mode = mode;
  overrides.realtime = realtime;
  const auto resolved = swarm::launcher::ResolveScenario(scenario_name, overrides);
  if (!resolved.scenario) {
    std::fprintf(stderr, "swarm: %s\n", resolved.error.c_str());
    return swarm::kExitBadInput;
  }
  const swarm::config::Scenario& scenario = *resolved.scenario;
  if (out_dir.empty()) out_dir = DefaultOutDir(scenario.name());
  const Verbosity verbosity =
      quiet ? Verbosity::kQuiet : (verbose ? Verbosity::kVerbose : Verbosity::kNormal);
  const std::string scenario_file = StartRunFolder(scenario, out_dir, verbosity);
  if (scenario_file.empty()) return swarm::kExitRuntimeError;

  swarm::launcher::TrialOptions trial;  // what every mode's trial shares
  trial.scenario_file = scenario_file;
  trial.bin_dir = BinDir();
  trial.dds_config = dds_config;
  trial.verbosity = verbosity;
  trial.record = !no_record;
  trial.agent_binary = agent_binary;
  trial.agent_wrapper = agent_wrapper;
  const auto start = std::chrono::steady_clock::now();
  std::vector<nlohmann::ordered_json> metrics;
  if (const int exit_code = RunModes(scenario, out_dir, trial, &metrics); exit_code != 0) {
    return exit_code;
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  FinishRun(scenario, out_dir, metrics, wall_s, verbosity);
  return swarm::kExitOk;
}

int Sweep(int argc, char** argv) {
  swarm::launcher::SweepOptions options;
  options.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  swarm::FlagSet flags("swarm sweep",
                       "Runs the scenario over the comms grid and writes sweep.csv, .md, .svg.");
  flags.Add("--scenario", &options.scenario, "shipped scenario name or a scenario file");
  flags.Add("--out", &options.out_dir, "sweep folder; empty: runs/sweep-<time>");
  flags.Add("--mode", &options.mode, "the greedy mode swept (greedy-ci or greedy-naive)");
  flags.Add("--duration", &options.duration_s, "simulated seconds per cell; 0: as in the scenario");
  flags.Add("--jobs", &options.jobs, "cells run at once");
  flags.Add("--cell-timeout", &options.cell_timeout_s, "seconds before a cell is stopped as hung");
  flags.Add("--resume", &options.resume, "keep cells of --out that already have a summary.json");
  if (const auto exit_code = flags.ParseOrExitCode(argc, argv, 2)) return *exit_code;
  const std::optional<swarm::Mode> mode = swarm::ParseMode(options.mode);
  if (!mode || !swarm::IsGreedy(*mode)) {
    std::fprintf(stderr, "swarm sweep: --mode must be greedy-ci, greedy-naive or greedy\n");
    return swarm::kExitBadInput;
  }
  if (options.jobs < 1 || options.jobs > 64 || options.duration_s < 0.0) {
    std::fprintf(stderr, "swarm sweep: --jobs must be in 1..64 and --duration >= 0\n");
    return swarm::kExitBadInput;
  }
  if (options.out_dir.empty()) options.out_dir = DefaultOutDir("sweep");
  options.swarm_binary = BinDir() + "/swarm";
  const auto cells = swarm::launcher::DefaultSweepCells(*mode);
  std::printf("swarm sweep: %zu cells of '%s', %d at a time, into %s\n", cells.size(),
              options.scenario.c_str(), options.jobs, options.out_dir.c_str());
  return swarm::launcher::RunSweep(options, cells);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "help") {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? swarm::kExitBadInput : swarm::kExitOk;
  }
  swarm::InstallStopSignalHandlers();
  const std::string command = argv[1];
  if (command == "run") return Run(argc, argv);
  if (command == "sweep") return Sweep(argc, argv);
  std::fprintf(stderr, "swarm: unknown command '%s'\n%s", command.c_str(), kUsage);
  return swarm::kExitBadInput;
}
