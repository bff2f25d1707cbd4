#include "launcher/report.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "world/arena_file.h"

namespace swarm::launcher {
namespace {

using Json = nlohmann::ordered_json;

// One row of errors.csv: the position error and both positions of one robot at one sample.
struct Sample {
  double t, error;
  double true_x, true_y, est_x, est_y;
};
// mode -> robot -> samples
using Series = std::map<std::string, std::map<int, std::vector<Sample>>>;

constexpr int kMaxPointsPerSeries = 2000;  // longer series are thinned evenly
constexpr int kMaxPointsPerTrack = 1500;   // the same for a trajectory
constexpr double kPlotW = 860, kPlotH = 320, kLeft = 60, kBottom = 40, kTop = 15, kRight = 15;
// The error axis spans at most this many decades below its top; smaller errors sit on the floor.
constexpr int kMaxDecades = 5;

std::string ModeColour(const std::string& mode, size_t index) {
  static const std::map<std::string, std::string> kKnown = {
      {"odometry", "#d62728"}, {"imu", "#1f77b4"}, {"greedy", "#2ca02c"}};
  static const char* kOthers[] = {"#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  const auto it = kKnown.find(mode);
  return it != kKnown.end() ? it->second : kOthers[index % 5];
}

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Base64(const std::string& bytes) {
  static const char* kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t chunk = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) chunk |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) chunk |= static_cast<uint8_t>(bytes[i + 2]);
    out += kAlphabet[(chunk >> 18) & 63];
    out += kAlphabet[(chunk >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(chunk >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[chunk & 63] : '=';
  }
  return out;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return in ? text.str() : std::string();
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::stringstream row(line); std::getline(row, cell, ',');) cells.push_back(cell);
  return cells;
}

// errors.csv: time_s,robot,true_x_m,...,position_error_m,... (columns found by name).
std::string ReadErrors(const std::string& path, std::map<int, std::vector<Sample>>* robots) {
  std::ifstream in(path);
  if (!in) return path + ": cannot open (did the mode finish?)";
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = SplitCsvLine(line);
  const char* const kColumns[] = {"time_s",   "robot",    "position_error_m", "true_x_m",
                                  "true_y_m", "est_x_m",  "est_y_m"};
  size_t col[7];
  for (size_t i = 0; i < 7; ++i) {
    col[i] = static_cast<size_t>(std::find(header.begin(), header.end(), kColumns[i]) -
                                 header.begin());
    if (col[i] >= header.size()) return path + ": missing the column " + kColumns[i];
  }
  for (int line_number = 2; std::getline(in, line); ++line_number) {
    const std::vector<std::string> cells = SplitCsvLine(line);
    if (cells.size() < header.size()) continue;
    try {
      (*robots)[std::stoi(cells[col[1]])].push_back(
          {std::stod(cells[col[0]]), std::stod(cells[col[2]]), std::stod(cells[col[3]]),
           std::stod(cells[col[4]]), std::stod(cells[col[5]]), std::stod(cells[col[6]])});
    } catch (const std::exception&) {
      return path + ":" + std::to_string(line_number) + ": not a number in the row";
    }
  }
  return {};
}

std::string Number(double value, int decimals = 3) {
  if (!std::isfinite(value)) return "-";
  std::ostringstream text;
  text.setf(std::ios::fixed);
  text.precision(decimals);
  text << value;
  return text.str();
}

std::string JsonCell(const Json& value) {
  if (value.is_number_float()) return Number(value.get<double>());
  if (value.is_null()) return "-";
  if (value.is_string()) return Escape(value.get<std::string>());
  return Escape(value.dump());
}

// The decades [bottom, top] of a log error axis (10^bottom .. 10^top metres) holding the
// robot's errors of every mode: top rounds the largest up, bottom the 5th percentile of the
// positive errors down, within kMaxDecades of the top.
std::pair<int, int> ErrorDecades(const Series& series, int robot_id) {
  std::vector<double> positive;
  for (const auto& [mode, robots] : series) {
    if (const auto it = robots.find(robot_id); it != robots.end()) {
      for (const Sample& s : it->second) {
        if (s.error > 0.0 && std::isfinite(s.error)) positive.push_back(s.error);
      }
    }
  }
  if (positive.empty()) return {-3, 0};
  std::sort(positive.begin(), positive.end());
  const int top = static_cast<int>(std::ceil(std::log10(positive.back())));
  const int low = static_cast<int>(std::floor(std::log10(positive[positive.size() / 20])));
  return {std::clamp(low, top - kMaxDecades, top - 1), top};
}

// The axes of the error plot: a decade grid (labelled) with 2..9 minor lines on the log error
// axis, and the time grid.
void ErrorAxes(std::ostringstream& svg, std::pair<int, int> decades, double t_max,
               const std::function<double(double)>& sx, const std::function<double(double)>& sy) {
  const double w = kPlotW - kLeft - kRight, h = kPlotH - kTop - kBottom;
  svg << "<rect class=\"frame\" x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << w
      << "\" height=\"" << h << "\"/>\n";
  for (int k = decades.first; k <= decades.second; ++k) {
    const double decade = std::pow(10.0, k);
    svg << "<line class=\"grid decade\" x1=\"" << kLeft << "\" x2=\"" << kLeft + w << "\" y1=\""
        << sy(decade) << "\" y2=\"" << sy(decade) << "\"/><text x=\"" << kLeft - 6 << "\" y=\""
        << sy(decade) + 4 << "\" text-anchor=\"end\">" << Number(decade, std::max(0, -k))
        << "</text>\n";
    for (int m = 2; m <= 9 && k < decades.second; ++m) {
      svg << "<line class=\"grid minor\" x1=\"" << kLeft << "\" x2=\"" << kLeft + w << "\" y1=\""
          << sy(m * decade) << "\" y2=\"" << sy(m * decade) << "\"/>";
    }
  }
  const double t_step = t_max >= 300 ? 60 : (t_max >= 60 ? 10 : (t_max >= 10 ? 5 : 1));
  for (double t = 0; t <= t_max + 1e-9; t += t_step) {
    svg << "<line class=\"grid\" y1=\"" << kTop << "\" y2=\"" << kTop + h << "\" x1=\"" << sx(t)
        << "\" x2=\"" << sx(t) << "\"/><text x=\"" << sx(t) << "\" y=\"" << kTop + h + 16
        << "\" text-anchor=\"middle\">" << Number(t, 0) << "</text>\n";
  }
  svg << "<text x=\"" << kLeft + w / 2 << "\" y=\"" << kPlotH - 4
      << "\" text-anchor=\"middle\">sim time [s]</text><text transform=\"translate(14 "
      << kTop + h / 2 << ") rotate(-90)\" text-anchor=\"middle\">position error [m], log scale"
      << "</text>\n";
}

// Figure 2 for one robot: every mode's error on one log axis (class "series", data-mode), so
// centimetres and metres are both readable. Errors below the axis floor are drawn on it.
std::string ErrorPlot(const Series& series, int robot_id, double duration_s,
                      const std::vector<std::string>& modes) {
  const std::pair<int, int> decades = ErrorDecades(series, robot_id);
  const double t_max = duration_s > 0 ? duration_s : 1.0;
  const double w = kPlotW - kLeft - kRight, h = kPlotH - kTop - kBottom;
  const std::function<double(double)> sx = [&](double t) { return kLeft + w * t / t_max; };
  const std::function<double(double)> sy = [&](double e) {
    const double decade = std::log10(std::max(e, std::pow(10.0, decades.first)));
    return kTop + h * (decades.second - decade) / (decades.second - decades.first);
  };

  std::ostringstream svg;
  svg << "<svg class=\"plot\" id=\"plot-robot-" << robot_id << "\" data-y-scale=\"log\" viewBox=\"0 0 "
      << kPlotW << ' ' << kPlotH << "\" role=\"img\" aria-label=\"position error of robot "
      << robot_id << "\">\n";
  ErrorAxes(svg, decades, t_max, sx, sy);
  for (size_t m = 0; m < modes.size(); ++m) {
    const auto mode_it = series.find(modes[m]);
    if (mode_it == series.end()) continue;
    const auto it = mode_it->second.find(robot_id);
    if (it == mode_it->second.end()) continue;
    const std::vector<Sample>& samples = it->second;
    const size_t stride = std::max<size_t>(1, samples.size() / kMaxPointsPerSeries);
    svg << "<polyline class=\"series\" data-mode=\"" << Escape(modes[m]) << "\" stroke=\""
        << ModeColour(modes[m], m) << "\" points=\"";
    for (size_t i = 0; i < samples.size(); i += stride) {
      svg << Number(sx(samples[i].t), 1) << ',' << Number(sy(samples[i].error), 1) << ' ';
    }
    svg << "\"><title>" << Escape(modes[m]) << "</title></polyline>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

std::string RobotColour(size_t index) {
  static const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                   "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
  return kPalette[index % 10];
}

// The walls as SVG lines in world coordinates (inside a group that flips y).
std::string WallLines(const world::Arena& arena) {
  std::ostringstream svg;
  svg << "<g class=\"walls\" stroke=\"#222\" stroke-width=\"0.08\" stroke-linecap=\"square\">";
  for (const world::Segment& s : arena.AllSegments()) {
    svg << "<line x1=\"" << s.a.x() << "\" y1=\"" << s.a.y() << "\" x2=\"" << s.b.x()
        << "\" y2=\"" << s.b.y() << "\"/>";
  }
  svg << "</g>";
  return svg.str();
}

// The arena's walls drawn like a map image: +y up, the square [-h, h]^2 fills the picture.
std::string GroundTruthSvg(const world::Arena& arena) {
  const double h = arena.half_extent_m;
  std::ostringstream svg;
  svg << "<svg class=\"map\" viewBox=\"" << -h << ' ' << -h << ' ' << 2 * h << ' ' << 2 * h
      << "\" aria-label=\"ground truth\"><rect x=\"" << -h << "\" y=\"" << -h << "\" width=\""
      << 2 * h << "\" height=\"" << 2 * h << "\" fill=\"#f4f4f4\"/><g transform=\"scale(1 -1)\">"
      << WallLines(arena) << "</g></svg>";
  return svg.str();
}

// One polyline (class "track", data-robot, data-kind "truth" or "estimate") in world metres.
void Track(std::ostringstream& svg, int robot_id, const std::vector<Sample>& samples,
           bool estimate, const std::string& colour) {
  const size_t stride = std::max<size_t>(1, samples.size() / kMaxPointsPerTrack);
  svg << "<polyline class=\"track\" data-robot=\"" << robot_id << "\" data-kind=\""
      << (estimate ? "estimate" : "truth") << "\" stroke=\"" << colour << "\""
      << (estimate ? " stroke-dasharray=\"5 3\"" : " stroke-opacity=\"0.55\"") << " points=\"";
  for (size_t i = 0; i < samples.size(); i += stride) {
    const Sample& s = samples[i];
    svg << Number(estimate ? s.est_x : s.true_x) << ',' << Number(estimate ? s.est_y : s.true_y)
        << ' ';
  }
  svg << "\"><title>robot " << robot_id << ' ' << (estimate ? "estimate" : "truth")
      << "</title></polyline>";
}

// One mode's trajectories over the arena: truth (solid) and estimate (dashed) of every robot,
// +y up. The view is the arena, widened to any estimate that drifted outside it.
std::string TrajectoryPlot(const std::string& mode, const std::map<int, std::vector<Sample>>& robots,
                           const std::vector<int>& robot_ids, const world::Arena* arena) {
  double half = arena ? arena->half_extent_m : 1.0;
  for (const auto& [id, samples] : robots) {
    for (const Sample& s : samples) {
      for (double v : {s.true_x, s.true_y, s.est_x, s.est_y}) {
        if (std::isfinite(v)) half = std::max(half, std::abs(v) * 1.02);
      }
    }
  }
  std::ostringstream svg;
  svg << "<svg class=\"trajectories\" data-mode=\"" << Escape(mode) << "\" viewBox=\"" << -half
      << ' ' << -half << ' ' << 2 * half << ' ' << 2 * half << "\" aria-label=\"trajectories, "
      << Escape(mode) << "\"><rect x=\"" << -half << "\" y=\"" << -half << "\" width=\""
      << 2 * half << "\" height=\"" << 2 * half << "\" fill=\"#fafafa\"/><g transform=\"scale(1 -1)\">";
  if (arena) svg << WallLines(*arena);
  for (size_t r = 0; r < robot_ids.size(); ++r) {
    const auto it = robots.find(robot_ids[r]);
    if (it == robots.end()) continue;
    Track(svg, robot_ids[r], it->second, false, RobotColour(r));
    Track(svg, robot_ids[r], it->second, true, RobotColour(r));
  }
  svg << "</g></svg>";
  return svg.str();
}

struct ReportInput {
  std::vector<std::string> modes;
  std::vector<int> robot_ids;
  Series series;
  std::optional<world::Arena> arena;
};

void WriteHead(std::ostringstream& html, const Json& summary, const ReportInput& in) {
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>greedy-swarm "
       << Escape(summary.value("scenario", "")) << " run</title>\n<style>\n"
       << "body{font-family:sans-serif;margin:1.5em;color:#222;max-width:1200px}\n"
       << "svg.plot{width:100%;max-width:880px;font-size:12px}\n"
       << "svg.plot .grid{stroke:#ddd;stroke-width:1}svg.plot .grid.minor{stroke:#f0f0f0}\n"
       << "svg.plot .frame{fill:none;stroke:#bbb}\n"
       << "svg.plot .series{fill:none;stroke-width:1.5}\n"
       << ".maps{display:flex;flex-wrap:wrap;gap:12px}.maps figure{margin:0;text-align:center}\n"
       << ".maps img,.maps svg.map{width:260px;height:260px;image-rendering:pixelated;"
       << "border:1px solid #999}\n"
       << ".maps svg.trajectories{width:380px;height:380px;border:1px solid #999}\n"
       << "svg.trajectories .track{fill:none;stroke-width:1.5;vector-effect:non-scaling-stroke}\n"
       << "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;"
       << "padding:3px 8px;text-align:right}th{background:#eee}\n"
       << ".legend span{display:inline-block;margin-right:1.2em}.legend i{display:inline-block;"
       << "width:24px;height:3px;vertical-align:middle;margin-right:4px}\n</style></head><body>\n";
  html << "<h1>greedy-swarm: scenario '" << Escape(summary.value("scenario", "")) << "'</h1>\n<p>"
       << in.robot_ids.size() << " robots, " << Number(summary.value("duration_s", 0.0), 0)
       << " s simulated, seed " << summary.value("seed", 0) << ", " << in.modes.size()
       << " modes, " << Number(summary.value("wall_s", 0.0), 1)
       << " s wall. Recordings: <code>&lt;mode&gt;/recording.mcap</code> (open in Foxglove).</p>\n";
}

void WriteErrorSection(std::ostringstream& html, const Json& summary, const ReportInput& in) {
  html << "<h2>Position error against time (the paper's Figure 2)</h2>\n<p><label>Robot "
       << "<select id=\"robot\">";
  for (int id : in.robot_ids) html << "<option value=\"" << id << "\">robot " << id << "</option>";
  html << "</select></label> (logarithmic error axis)</p>\n<p class=\"legend\">";
  for (size_t m = 0; m < in.modes.size(); ++m) {
    html << "<span><i style=\"background:" << ModeColour(in.modes[m], m) << "\"></i>"
         << Escape(in.modes[m]) << "</span>";
  }
  html << "</p>\n";
  for (int id : in.robot_ids) {
    html << ErrorPlot(in.series, id, summary.value("duration_s", 0.0), in.modes);
  }
}

void WriteTrajectorySection(std::ostringstream& html, const ReportInput& in) {
  html << "<h2>Trajectories: truth (solid) and estimate (dashed) per robot</h2>\n"
       << "<p class=\"legend\">";
  for (size_t r = 0; r < in.robot_ids.size(); ++r) {
    html << "<span><i style=\"background:" << RobotColour(r) << "\"></i>robot " << in.robot_ids[r]
         << "</span>";
  }
  html << "</p>\n<div class=\"maps\">";
  for (const std::string& mode : in.modes) {
    const auto it = in.series.find(mode);
    if (it == in.series.end()) continue;
    html << "<figure>" << TrajectoryPlot(mode, it->second, in.robot_ids, in.arena ? &*in.arena : nullptr)
         << "<figcaption>" << Escape(mode) << "</figcaption></figure>";
  }
  html << "</div>\n";
}

void WriteMapSection(std::ostringstream& html, const std::string& run_dir, const ReportInput& in) {
  html << "<h2>Maps (the paper's Figure 3): ground truth and each mode's final map</h2>\n";
  for (int id : in.robot_ids) {
    html << "<h3>Robot " << id << "</h3><div class=\"maps\">";
    if (in.arena) {
      html << "<figure>" << GroundTruthSvg(*in.arena)
           << "<figcaption>ground truth</figcaption></figure>";
    }
    for (const std::string& mode : in.modes) {
      const std::string png =
          ReadFile(run_dir + "/" + mode + "/map_robot_" + std::to_string(id) + ".png");
      html << "<figure>";
      if (png.empty()) {
        html << "<div>(no map)</div>";
      } else {
        html << "<img alt=\"" << Escape(mode) << " map of robot " << id
             << "\" src=\"data:image/png;base64," << Base64(png) << "\">";
      }
      html << "<figcaption>" << Escape(mode) << "</figcaption></figure>";
    }
    html << "</div>\n";
  }
}

// The summary table as `swarm run` prints it, then any further per-mode statistics.
void WriteTables(std::ostringstream& html, const Json& summary) {
  html << "<h2>Summary</h2>\n<table id=\"summary\"><tr><th>mode</th><th>robot</th><th>peak [m]"
       << "</th><th>rmse [m]</th><th>final [m]</th><th>heading rmse [rad]</th><th>NEES mean</th>"
       << "<th>&eta; [%]</th></tr>\n";
  for (const auto& [mode, m] : summary.at("modes").items()) {
    for (const auto& [robot, r] : m.at("robots").items()) {
      html << "<tr><td>" << Escape(mode) << "</td><td>" << Escape(robot) << "</td><td>"
           << JsonCell(r.value("peak_m", Json())) << "</td><td>"
           << JsonCell(r.value("rmse_m", Json())) << "</td><td>"
           << JsonCell(r.value("final_m", Json())) << "</td><td>"
           << JsonCell(r.value("heading_rmse_rad", Json())) << "</td><td>"
           << JsonCell(r.value("nees_mean", Json())) << "</td><td></td></tr>\n";
    }
    html << "<tr><th>" << Escape(mode) << "</th><th>worst</th><th>"
         << JsonCell(m.value("peak_m", Json())) << "</th><th></th><th></th><th></th><th></th><th>"
         << JsonCell(m.value("eta_percent", Json())) << "</th></tr>\n";
  }
  html << "</table>\n";
  bool extra_header = false;
  for (const auto& [mode, m] : summary.at("modes").items()) {
    for (const auto& [key, value] : m.items()) {
      if (key == "robots" || key == "peak_m" || key == "eta_percent") continue;
      if (!extra_header) {
        html << "<h2>Further statistics (per mode)</h2>\n<table id=\"extra\"><tr><th>mode</th>"
             << "<th>statistic</th><th>value</th></tr>\n";
        extra_header = true;
      }
      html << "<tr><td>" << Escape(mode) << "</td><td>" << Escape(key) << "</td><td>"
           << JsonCell(value) << "</td></tr>\n";
    }
  }
  if (extra_header) html << "</table>\n";
}

// The robot selector: shows the chosen robot's error plot only.
void WriteScript(std::ostringstream& html) {
  html << "<script>\n(function () {\n  var select = document.getElementById('robot');\n"
       << "  function show() {\n    var plots = document.querySelectorAll('svg.plot');\n"
       << "    for (var i = 0; i < plots.length; i++) {\n"
       << "      plots[i].style.display = plots[i].id === 'plot-robot-' + select.value ? '' : "
       << "'none';\n    }\n  }\n  select.addEventListener('change', show);\n  show();\n})();\n"
       << "</script>\n</body></html>\n";
}

}  // namespace

std::string WriteReport(const std::string& run_dir, const Json& summary,
                        const config::Scenario& scenario) {
  ReportInput in;
  for (const auto& [mode, unused] : summary.at("modes").items()) in.modes.push_back(mode);
  for (const config::Robot& robot : scenario.robot()) in.robot_ids.push_back(robot.id());
  for (const std::string& mode : in.modes) {
    if (std::string error = ReadErrors(run_dir + "/" + mode + "/errors.csv", &in.series[mode]);
        !error.empty()) {
      return error;
    }
  }
  // Without the arena the report still draws everything else (no walls, no ground truth).
  world::ArenaParseResult arena = world::LoadScenarioArena(scenario, run_dir + "/scenario.pbtxt");
  in.arena = std::move(arena.arena);

  std::ostringstream html;
  WriteHead(html, summary, in);
  WriteErrorSection(html, summary, in);
  WriteTrajectorySection(html, in);
  WriteMapSection(html, run_dir, in);
  WriteTables(html, summary);
  WriteScript(html);

  const std::string path = run_dir + "/report.html";
  std::ofstream out(path, std::ios::binary);
  out << html.str();
  out.close();
  if (!out) return path + ": cannot write the report";
  return {};
}

}  // namespace swarm::launcher
