#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "scenario.pb.h"

namespace swarm::launcher {

// Writes `<run_dir>/report.html`: one self-contained page (inline SVG, inline PNG maps as data
// URIs, a few lines of inline script, no network) with the paper's Figure 2 for this run
// (position error against time on a log axis, one series per mode, per robot selectable), one
// trajectory plot per mode (every robot's true and estimated path over the arena's walls),
// Figure 3 (the arena's ground truth beside each mode's final map per robot), the summary
// table and any further per-mode statistics (e.g. comms) found in `summary`. Reads
// `<run_dir>/<mode>/errors.csv` and `map_robot_<id>.png` of every mode in `summary["modes"]`.
// `scenario` is the resolved scenario written to `<run_dir>/scenario.pbtxt` (its arena file
// gives the walls; without it the page has no walls). Returns "" or an error line.
std::string WriteReport(const std::string& run_dir, const nlohmann::ordered_json& summary,
                        const config::Scenario& scenario);

}  // namespace swarm::launcher
