#include "world/arena_file.h"

#include <filesystem>
#include <fstream>

#include "common/config/scenario_loader.h"

namespace swarm::world {
namespace {

// The 1-based line of `scenario_path` whose first token is the arena_file field, or 0. The
// text format allows other spellings (a field split over lines); they only lose the pointer.
int ArenaFileLine(const std::string& scenario_path) {
  std::ifstream in(scenario_path);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line.compare(start, 10, "arena_file") != 0) continue;
    const size_t colon = line.find_first_not_of(" \t", start + 10);
    if (colon != std::string::npos && line[colon] == ':') return number;
  }
  return 0;
}

}  // namespace

ArenaParseResult LoadArenaFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) {
    ArenaParseResult result;
    result.error = path + ": cannot open arena file (check the path)";
    return result;
  }
  return ParseArenaCsv(file, path);
}

ArenaParseResult LoadScenarioArena(const config::Scenario& scenario,
                                   const std::string& scenario_path) {
  const std::string directory = std::filesystem::path(scenario_path).parent_path().string();
  ArenaParseResult result = LoadArenaFile(config::ArenaPath(scenario, directory));
  if (!result.error.empty()) {
    const int line = ArenaFileLine(scenario_path);
    result.error += "; arena_file is set at ";
    result.error += scenario_path;
    if (line > 0) result.error += ':' + std::to_string(line);
    result.error += " (relative paths start at that file's folder)";
  }
  return result;
}

}  // namespace swarm::world
