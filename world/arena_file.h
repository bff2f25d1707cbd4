#pragma once

#include <string>

#include "scenario.pb.h"
#include "world/core/arena.h"

namespace swarm::world {

// The process side of the arena: the core parses streams (ParseArenaCsv), these open files.

// Opens the arena CSV at `path` and parses it. Errors start with `path`: "<path>:<line>: ..."
// for a bad row, "<path>: cannot open arena file ..." when it cannot be read.
ArenaParseResult LoadArenaFile(const std::string& path);

// The arena of `scenario`, read from the file at `scenario_path`: its arena_file resolved
// against that file's folder (config::ArenaPath). An error names the arena file and line as
// LoadArenaFile does, then the scenario line that sets arena_file, when one can be found.
ArenaParseResult LoadScenarioArena(const config::Scenario& scenario,
                                   const std::string& scenario_path);

}  // namespace swarm::world
