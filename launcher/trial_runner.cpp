#include "launcher/trial_runner.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <sstream>
#include <thread>

#include "common/process/exit_codes.h"
#include "common/process/stop_signal.h"
#include "launcher/process_group.h"

namespace swarm::launcher {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

std::vector<std::string> CommonArgs(const TrialOptions& options) {
  std::vector<std::string> args = {"--scenario", options.scenario_file, "--run-id", options.run_id};
  if (!options.dds_config.empty()) {
    args.push_back("--dds-config");
    args.push_back(options.dds_config);
  }
  return args;
}

// Shows "PROGRESS sim duration wall" lines from the world: a live line on a terminal, a
// plain line every 10 % otherwise (CI logs).
class ProgressView {
 public:
  ProgressView(std::string mode, Verbosity verbosity)
      : mode_(std::move(mode)), verbosity_(verbosity), tty_(isatty(STDOUT_FILENO) != 0) {}

  void Update(const std::string& line) {
    double sim_s = 0, duration_s = 0, wall_s = 0;
    if (std::sscanf(line.c_str(), "PROGRESS %lf %lf %lf", &sim_s, &duration_s, &wall_s) != 3 ||
        duration_s <= 0.0 || verbosity_ == Verbosity::kQuiet) {
      return;
    }
    const double fraction = std::min(1.0, sim_s / duration_s);
    const double factor = wall_s > 0.0 ? sim_s / wall_s : 0.0;
    const double eta_s = factor > 0.0 ? (duration_s - sim_s) / factor : 0.0;
    if (tty_) {
      std::printf("\r[%s] sim %6.1f / %.0f s  %5.1f %%  %6.1fx real time  ETA %4.0f s ",
                  mode_.c_str(), sim_s, duration_s, 100.0 * fraction, factor, eta_s);
      std::fflush(stdout);
      shown_line_ = true;
    } else if (fraction >= next_fraction_) {
      std::printf("[%s] sim %.1f / %.0f s (%.0f %%), %.1fx real time, ETA %.0f s\n",
                  mode_.c_str(), sim_s, duration_s, 100.0 * fraction, factor, eta_s);
      std::fflush(stdout);
      while (next_fraction_ <= fraction) next_fraction_ += 0.1;
    }
  }

  void Finish() {
    if (shown_line_) std::printf("\n");
    shown_line_ = false;
  }

 private:
  std::string mode_;
  Verbosity verbosity_;
  bool tty_;
  bool shown_line_ = false;
  double next_fraction_ = 0.1;
};

// The agent's executable and leading arguments: `agent_wrapper`'s words (if any) run
// `agent_binary` (or bin_dir/agent). For the emulated cross test (deploy/).
ChildSpec AgentSpec(const TrialOptions& options, const std::string& name) {
  const std::string binary =
      options.agent_binary.empty() ? options.bin_dir + "/agent" : options.agent_binary;
  std::vector<std::string> words;
  std::istringstream wrapper(options.agent_wrapper);
  for (std::string word; wrapper >> word;) words.push_back(word);
  ChildSpec spec{name, binary, {}, options.mode_dir + "/logs/" + name + ".log"};
  if (!words.empty()) {
    spec.executable = words.front();
    spec.args.assign(words.begin() + 1, words.end());
    spec.args.push_back(binary);
  }
  return spec;
}

std::string DescribeExits(const std::vector<ChildExit>& exits) {
  std::ostringstream text;
  for (size_t i = 0; i < exits.size(); ++i) text << (i ? "; " : "") << exits[i].Describe();
  return text.str();
}

// The wall time a trial may take, bounded whatever happens: lockstep may run at any speed,
// real time at its rate.
double TrialTimeLimit_s(const config::Scenario& scenario) {
  const bool realtime = scenario.timing().pacing() == config::Timing::REALTIME;
  const double expected_s = realtime ? scenario.duration_s() / scenario.timing().rate() : 0.0;
  return scenario.timing().startup_timeout_s() + 60.0 + expected_s * 1.5 +
         (realtime ? 0.0 : scenario.duration_s() * 0.5);
}

// The processes of one mode's trial, in start order: monitor, the agents (or the centralized
// reference in their place), then `world_name`, the world or a replayed dataset (replay/), which
// to the others is the world.
std::vector<ChildSpec> TrialChildren(const config::Scenario& scenario, const TrialOptions& options,
                                     const std::string& world_name) {
  const std::vector<std::string> common = CommonArgs(options);
  std::vector<ChildSpec> specs;
  ChildSpec monitor{"monitor", options.bin_dir + "/monitor", common,
                    options.mode_dir + "/logs/monitor.log"};
  monitor.args.insert(monitor.args.end(), {"--mode", options.mode_label, "--out", options.mode_dir});
  if (!options.record) monitor.args.push_back("--no-record");
  specs.push_back(monitor);
  if (options.mode == Mode::kCentralized) {
    // One joint filter stands in for every agent (agent/centralized/).
    ChildSpec centralized{"centralized", options.bin_dir + "/centralized", common,
                          options.mode_dir + "/logs/centralized.log"};
    specs.push_back(centralized);
  }
  for (const config::Robot& robot : scenario.robot()) {
    if (options.mode == Mode::kCentralized) break;
    const std::string name = "agent_" + std::to_string(robot.id());
    ChildSpec agent = AgentSpec(options, name);
    agent.args.insert(agent.args.end(), common.begin(), common.end());
    agent.args.insert(agent.args.end(), {"--id", std::to_string(robot.id()), "--mode", ModeName(options.mode)});
    specs.push_back(agent);
  }
  ChildSpec world{world_name, options.bin_dir + "/" + world_name, common,
                  options.mode_dir + "/logs/" + world_name + ".log", true};
  specs.push_back(world);
  return specs;
}

}  // namespace

TrialResult RunTrial(const config::Scenario& scenario, const TrialOptions& options) {
  TrialResult result;
  const auto start = Clock::now();
  ProcessGroup group;

  const std::string world_name = scenario.has_replay() ? "replay" : "world";
  for (const ChildSpec& spec : TrialChildren(scenario, options, world_name)) {
    if (const std::string error = group.Spawn(spec); !error.empty()) {
      result.exit_code = kExitRuntimeError;
      result.error = error;
      return result;
    }
  }

  const double limit_s = TrialTimeLimit_s(scenario);
  ProgressView progress(options.mode_label, options.verbosity);
  std::vector<ChildExit> exits;
  auto world_done_at = Clock::time_point::max();
  std::string failure;

  while (group.running_count() > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const std::string& line : group.ReadLines()) progress.Update(line);
    for (const ChildExit& exit : group.Reap()) {
      exits.push_back(exit);
      if (exit.signaled || exit.exit_code != 0) failure = exit.Describe();
      if (exit.name == world_name) world_done_at = Clock::now();
    }
    if (StopRequested()) {
      failure = "interrupted by signal " + std::to_string(StopSignalNumber());
      result.exit_code = kExitInterrupted;
    }
    if (failure.empty() && Seconds(Clock::now() - start).count() > limit_s) {
      failure = "trial exceeded its time limit of " + std::to_string(static_cast<int>(limit_s)) + " s";
      result.exit_code = kExitTimeout;
    }
    // After the world, the others have this long to write their results and leave.
    if (failure.empty() && Seconds(Clock::now() - world_done_at).count() > 30.0) {
      failure = "agents or monitor did not exit within 30 s after the " + world_name;
      result.exit_code = kExitTimeout;
    }
    if (!failure.empty()) {
      for (const ChildExit& exit : group.StopAll(std::chrono::milliseconds(3000))) exits.push_back(exit);
      break;
    }
  }
  progress.Finish();
  result.wall_s = Seconds(Clock::now() - start).count();
  if (!failure.empty()) {
    if (result.exit_code == 0) result.exit_code = kExitRuntimeError;
    result.error = "[" + options.mode_label + "] " + failure + " (logs in " + options.mode_dir +
                   "/logs); exits: " + DescribeExits(exits);
  } else if (options.verbosity == Verbosity::kVerbose) {
    std::printf("[%s] %s\n", options.mode_label.c_str(), DescribeExits(exits).c_str());
  }
  return result;
}

}  // namespace swarm::launcher
