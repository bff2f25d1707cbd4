#include "launcher/sweep_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace swarm::launcher {
namespace {

std::string Fixed(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), "%.*f", digits, value);
  return text;
}

const SweepResult* Find(const std::vector<SweepResult>& results, const std::string& row,
                        const std::string& mode_or_policy) {
  for (const SweepResult& r : results) {
    if (r.cell.row == row && (ModeName(r.cell.mode) == mode_or_policy || r.cell.late_policy == mode_or_policy)) {
      return &r;
    }
  }
  return nullptr;
}

std::string RmseCell(const SweepResult& r) { return r.ok ? Fixed(r.mean_rmse_m, 3) : "failed"; }

}  // namespace

std::string FormatSweepMarkdown(const std::vector<SweepResult>& results) {
  std::vector<double> losses, latencies;
  std::map<std::pair<double, double>, const SweepResult*> grid;
  for (const SweepResult& r : results) {
    if (r.cell.row != "grid") continue;
    if (std::find(losses.begin(), losses.end(), r.cell.loss) == losses.end()) losses.push_back(r.cell.loss);
    if (std::find(latencies.begin(), latencies.end(), r.cell.latency_ms) == latencies.end()) {
      latencies.push_back(r.cell.latency_ms);
    }
    grid[{r.cell.latency_ms, r.cell.loss}] = &r;
  }
  std::ostringstream md;
  const std::string mode = results.empty() ? "" : ModeName(results.front().cell.mode);
  md << "Mean position RMSE [m] of " << mode << " over the non-anchor robots (late policy replay)\n\n";
  md << "| latency \\ loss |";
  for (const double loss : losses) md << ' ' << Fixed(loss * 100, 0) << " % |";
  md << "\n|---|";
  for (size_t i = 0; i < losses.size(); ++i) md << "---|";
  md << '\n';
  for (const double latency : latencies) {
    md << "| " << Fixed(latency, 0) << " ms |";
    for (const double loss : losses) {
      const auto it = grid.find({latency, loss});
      md << ' ' << (it == grid.end() ? "" : RmseCell(*it->second)) << " |";
    }
    md << '\n';
  }
  md << "\n| other cells | mean RMSE [m] | NEES | sent | dropped | late fused | too old |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const SweepResult& r : results) {
    if (r.cell.row == "grid") continue;
    std::string label;
    if (r.cell.row == "burst") {
      label = "burst: loss " + Fixed(r.cell.loss * 100, 0) + " % in bursts of " +
              Fixed(r.cell.burst_length, 0) + ", " + Fixed(r.cell.latency_ms, 0) + " ms";
    } else if (r.cell.row == "late-policy") {
      label = "late policy " + r.cell.late_policy + ", " + Fixed(r.cell.latency_ms, 0) + " ms";
    } else {
      label = std::string("baseline ") + ModeName(r.cell.mode);
    }
    md << "| " << label << " | " << RmseCell(r) << " | " << Fixed(r.nees_mean, 2) << " | "
       << r.sent << " | " << r.dropped << " | " << r.late_fused << " | " << r.too_old << " |\n";
  }
  return md.str();
}

std::string WriteSweepOutputs(const std::string& directory, const std::vector<SweepResult>& results) {
  std::ofstream csv(directory + "/sweep.csv");
  csv << "cell,row,mode,loss,latency_ms,burst_length,late_policy,ok,mean_rmse_m,worst_peak_m,"
         "nees_mean,sent,dropped,late_fused,too_old\n";
  for (const SweepResult& r : results) {
    csv << r.cell.name << ',' << r.cell.row << ',' << ModeName(r.cell.mode) << ',' << r.cell.loss << ','
        << r.cell.latency_ms << ',' << r.cell.burst_length << ',' << r.cell.late_policy << ','
        << (r.ok ? 1 : 0) << ',' << Fixed(r.mean_rmse_m, 5) << ',' << Fixed(r.worst_peak_m, 5)
        << ',' << Fixed(r.nees_mean, 3) << ',' << r.sent << ',' << r.dropped << ','
        << r.late_fused << ',' << r.too_old << '\n';
  }
  if (!csv) return directory + "/sweep.csv: cannot write";
  std::ofstream(directory + "/sweep.md") << FormatSweepMarkdown(results);

  // RMSE against loss, one line per latency; imu-only and centralized as dashed references.
  constexpr double kW = 640, kH = 400, kLeft = 60, kRight = 150, kTop = 20, kBottom = 50;
  double y_max = 0.0;
  // Scaled to what is drawn: the late-policy cells (fusing late as current can be far worse)
  // are in the table, not on the plot.
  for (const SweepResult& r : results) {
    if (r.ok && (r.cell.row == "grid" || r.cell.row == "baseline")) {
      y_max = std::max(y_max, r.mean_rmse_m);
    }
  }
  y_max = y_max > 0.0 ? 1.1 * y_max : 1.0;
  const auto sx = [&](double loss) { return kLeft + loss * (kW - kLeft - kRight); };
  const auto sy = [&](double rmse) { return kTop + (1.0 - rmse / y_max) * (kH - kTop - kBottom); };
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << kW << ' ' << kH
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (int i = 0; i <= 5; ++i) {
    const double v = y_max * i / 5.0;
    svg << "<line x1=\"" << kLeft << "\" x2=\"" << sx(1.0) << "\" y1=\"" << sy(v) << "\" y2=\""
        << sy(v) << "\" stroke=\"#ddd\"/><text x=\"" << kLeft - 6 << "\" y=\"" << sy(v) + 4
        << "\" text-anchor=\"end\">" << Fixed(v, 3) << "</text>\n";
  }
  for (int i = 0; i <= 10; i += 2) {
    svg << "<text x=\"" << sx(i / 10.0) << "\" y=\"" << kH - kBottom + 16
        << "\" text-anchor=\"middle\">" << i * 10 << " %</text>\n";
  }
  svg << "<text x=\"" << sx(0.5) << "\" y=\"" << kH - 8
      << "\" text-anchor=\"middle\">peer message loss</text>\n"
      << "<text x=\"14\" y=\"" << sy(y_max / 2) << "\" transform=\"rotate(-90 14 " << sy(y_max / 2)
      << ")\" text-anchor=\"middle\">mean position RMSE [m]</text>\n";
  const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};
  std::map<double, std::vector<const SweepResult*>> by_latency;
  for (const SweepResult& r : results) {
    if (r.cell.row == "grid" && r.ok) by_latency[r.cell.latency_ms].push_back(&r);
  }
  int series = 0;
  // The legend sits low in the right margin; the baselines' labels sit at their own heights.
  double legend_y = kH - kBottom - 18.0 * static_cast<double>(by_latency.size()) + 12.0;
  for (auto& [latency, points] : by_latency) {
    std::sort(points.begin(), points.end(),
              [](const SweepResult* a, const SweepResult* b) { return a->cell.loss < b->cell.loss; });
    const char* colour = colours[series++ % 6];
    svg << "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" << colour << "\" points=\"";
    for (const SweepResult* p : points) svg << sx(p->cell.loss) << ',' << sy(p->mean_rmse_m) << ' ';
    svg << "\"/>\n";
    svg << "<text x=\"" << sx(1.0) + 12 << "\" y=\"" << legend_y << "\" fill=\"" << colour
        << "\">latency " << Fixed(latency, 0) << " ms</text>\n";
    legend_y += 18;
  }
  for (const Mode baseline : {Mode::kImu, Mode::kCentralized}) {
    const SweepResult* r = Find(results, "baseline", ModeName(baseline));
    if (r == nullptr || !r->ok) continue;
    svg << "<line x1=\"" << kLeft << "\" x2=\"" << sx(1.0) << "\" y1=\"" << sy(r->mean_rmse_m)
        << "\" y2=\"" << sy(r->mean_rmse_m) << "\" stroke=\"#555\" stroke-dasharray=\"6 4\"/>\n"
        << "<text x=\"" << sx(1.0) + 12 << "\" y=\"" << sy(r->mean_rmse_m) + 4 << "\">" << ModeName(baseline)
        << "</text>\n";
  }
  svg << "</svg>\n";
  std::ofstream out(directory + "/sweep.svg");
  out << svg.str();
  if (!out) return directory + "/sweep.svg: cannot write";
  return "";
}

}  // namespace swarm::launcher
