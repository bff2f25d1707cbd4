#pragma once

#include <optional>
#include <string>

#include "common/config/mode.h"
#include "scenario.pb.h"

namespace swarm::config {

struct ScenarioLoadResult {
  std::optional<Scenario> scenario;
  // One line, "<file>:<line>:<column>: <what is wrong>" (line/column where known), when
  // `scenario` is empty.
  std::string error;
  std::string directory;  // folder of the file, for resolving arena_file
};

// Reads a scenario in Protocol Buffers text format and validates it (see ValidateScenario).
ScenarioLoadResult LoadScenario(const std::string& path);

// Parses `text` as if read from `name` (for tests and for the resolved copy in a run folder).
ScenarioLoadResult ParseScenario(const std::string& text, const std::string& name);

// Writes `scenario` in text format; returns "" or an error line.
std::string WriteScenario(const Scenario& scenario, const std::string& path);

// Resolves `arena_file` against the scenario's folder.
std::string ArenaPath(const Scenario& scenario, const std::string& scenario_directory);

}  // namespace swarm::config
