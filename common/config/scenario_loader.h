#pragma once

#include <optional>
#include <string>

#include "common/config/mode.h"
#include "scenario.pb.h"

namespace swarm::config {

struct ScenarioLoadResult {
  std::optional<Scenario> scenario;
  // One line when `scenario` is empty: "<file>:<line>:<column>: <what is wrong>" for a parse
  // error, "<file>:<line>:<column>: <field path>: <what is wrong>" for a bad value (line and
  // column where the file wrote it, e.g. "s.pbtxt:9:13: comms.partition[0].end_s: ...").
  std::string error;
  std::string directory;  // folder of the file, for resolving arena_file
};

// Reads a scenario in Protocol Buffers text format and validates it: the run's own fields
// (name, arena_file, duration_s, robots with unique ids >= 1, modes), then every component's
// block through its Create...Options (common/config/*_options.h). The first error is returned,
// at the line:column of the field it names.
ScenarioLoadResult LoadScenario(const std::string& path);

// Parses `text` as if read from `name` (for tests and for the resolved copy in a run folder).
ScenarioLoadResult ParseScenario(const std::string& text, const std::string& name);

// Writes `scenario` in text format; returns "" or an error line.
std::string WriteScenario(const Scenario& scenario, const std::string& path);

// Resolves `arena_file` against the scenario's folder.
std::string ArenaPath(const Scenario& scenario, const std::string& scenario_directory);

}  // namespace swarm::config
