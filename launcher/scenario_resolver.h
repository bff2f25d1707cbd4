#pragma once

#include <optional>
#include <string>

#include "scenario.pb.h"

namespace swarm::launcher {

// Flags of `swarm run` that override the scenario; unset ones leave it as it is.
struct ScenarioOverrides {
  std::optional<int> robots;
  std::optional<double> duration_s;
  std::optional<uint64_t> seed;
  std::optional<std::string> mode;  // a mode, or "all" for the scenario's list
  bool realtime = false;
  std::optional<double> rate;
  // Global link faults: replace the scenario's comms.faults fields they name.
  std::optional<double> loss;
  std::optional<double> latency_ms;
  std::optional<double> jitter_ms;
  std::optional<double> burst_length;
  std::optional<std::string> late_policy;  // replay | as-current | drop
  // The dataset folder a replay scenario reads (its replay.dataset_path), relative to the
  // working directory.
  std::optional<std::string> dataset;
};

struct ResolvedScenario {
  std::optional<config::Scenario> scenario;  // arena_file made absolute, overrides applied
  std::string source_path;
  std::string error;                         // one line when `scenario` is empty
};

// `name_or_path` is a shipped scenario name (scenarios/NAME.pbtxt) or a file path.
// More robots than the file lists get start poses in free space, chosen deterministically
// from the seed; fewer keep the first N. A replay scenario is completed from its dataset
// (robots' start poses, landmarks, duration: replay/scenario_options.h), which is read and
// checked here, so a bad dataset is a bad-input error before anything starts.
ResolvedScenario ResolveScenario(const std::string& name_or_path, const ScenarioOverrides& overrides);

// Where the shipped scenarios are (the source tree's scenarios/ folder, or beside the binary).
std::string ShippedScenarioDirectory();

}  // namespace swarm::launcher
