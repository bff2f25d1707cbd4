#include "launcher/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "common/config/mode.h"

namespace swarm::launcher {
namespace {

double WorstPeak(const nlohmann::ordered_json& robots) {
  double worst = 0.0;
  for (const auto& [id, robot] : robots.items()) {
    if (robot["peak_m"].is_number()) worst = std::max(worst, robot["peak_m"].get<double>());
  }
  return worst;
}

std::string Cell(const nlohmann::ordered_json& value, const char* format) {
  if (!value.is_number()) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), format, value.get<double>());
  return text;
}

// Chi-square quantile by Wilson-Hilferty: within 0.1 % for the hundreds of degrees of
// freedom a mean NEES band uses.
double ChiSquareQuantileApprox(double dof, double z) {
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

// Mean NEES over the non-anchor robots, the 95 % band for it, and the fused/gated totals.
void AddConsistency(const nlohmann::ordered_json& robots, nlohmann::ordered_json* entry) {
  double nees_sum = 0.0, position_sum = 0.0, heading_sum = 0.0, effective = 0.0;
  int counted = 0, parts_counted = 0;
  int64_t fused = 0, gated = 0;
  for (const auto& [id, robot] : robots.items()) {
    fused += robot.value("fused", 0);
    gated += robot.value("gated", 0);
    if (robot.value("anchor", false) || !robot["nees_mean"].is_number()) continue;
    nees_sum += robot["nees_mean"].get<double>();
    effective += robot.value("nees_effective_samples", 0.0);
    ++counted;
    if (robot.contains("position_nees_mean") && robot["position_nees_mean"].is_number() &&
        robot.contains("heading_nees_mean") && robot["heading_nees_mean"].is_number()) {
      position_sum += robot["position_nees_mean"].get<double>();
      heading_sum += robot["heading_nees_mean"].get<double>();
      ++parts_counted;
    }
  }
  (*entry)["fused"] = fused;
  (*entry)["gated"] = gated;
  (*entry)["nees_mean"] = counted > 0 ? nlohmann::ordered_json(nees_sum / counted) : nullptr;
  // Which part of the covariance is off: position (2 dof, expected 2), heading (1, expected 1).
  (*entry)["position_nees_mean"] =
      parts_counted > 0 ? nlohmann::ordered_json(position_sum / parts_counted) : nullptr;
  (*entry)["heading_nees_mean"] =
      parts_counted > 0 ? nlohmann::ordered_json(heading_sum / parts_counted) : nullptr;
  if (effective >= 1.0) {
    // The mean of n independent 3-dof NEES samples is chi-square(3 n) / n.
    constexpr double kZ975 = 1.959963985;
    (*entry)["nees_band"] = {ChiSquareQuantileApprox(3.0 * effective, -kZ975) / effective,
                             ChiSquareQuantileApprox(3.0 * effective, kZ975) / effective};
  } else {
    (*entry)["nees_band"] = nullptr;
  }
}

}  // namespace

double ErrorReductionPercent(double peak_m, double baseline_peak_m) {
  return 100.0 * (1.0 - peak_m / baseline_peak_m);
}

nlohmann::ordered_json BuildSummary(const std::string& scenario, uint64_t seed, double duration_s,
                            double wall_s, const std::vector<nlohmann::ordered_json>& mode_metrics) {
  const nlohmann::ordered_json* odometry = nullptr;
  for (const nlohmann::ordered_json& metrics : mode_metrics) {
    if (ParseMode(metrics["mode"].get<std::string>()) == Mode::kOdometry) odometry = &metrics;
  }
  nlohmann::ordered_json modes = nlohmann::ordered_json::object();
  for (const nlohmann::ordered_json& metrics : mode_metrics) {
    const std::string mode = metrics["mode"];
    nlohmann::ordered_json entry;
    entry["robots"] = metrics["robots"];
    entry["peak_m"] = WorstPeak(metrics["robots"]);
    entry["wall_s"] = metrics["wall_s"];
    entry["steps"] = metrics["steps"];
    entry["eta_percent"] = nullptr;
    AddConsistency(metrics["robots"], &entry);
    if (metrics.contains("comms")) entry["comms"] = metrics["comms"];
    if (odometry != nullptr && ParseMode(mode) != Mode::kOdometry) {
      const double baseline = WorstPeak((*odometry)["robots"]);
      if (baseline > 0.0) {
        entry["eta_percent"] = ErrorReductionPercent(entry["peak_m"].get<double>(), baseline);
        for (auto& [id, robot] : entry["robots"].items()) {
          const auto& base_robot = (*odometry)["robots"][id];
          if (robot["peak_m"].is_number() && base_robot.is_object() &&
              base_robot["peak_m"].is_number() && base_robot["peak_m"].get<double>() > 0.0) {
            robot["eta_percent"] = ErrorReductionPercent(robot["peak_m"].get<double>(),
                                                         base_robot["peak_m"].get<double>());
          }
        }
      }
    }
    modes[mode] = entry;
  }
  return {{"scenario", scenario}, {"seed", seed},   {"duration_s", duration_s},
          {"wall_s", wall_s},     {"modes", modes}};
}

std::string FormatTable(const nlohmann::ordered_json& summary) {
  std::string table;
  char line[256];
  std::snprintf(line, sizeof(line), "%-13s %6s %9s %9s %9s %10s %8s %8s\n", "mode", "robot",
                "peak [m]", "rmse [m]", "final [m]", "head [rad]", "NEES", "eta [%]");
  table += line;
  for (const auto& [mode, entry] : summary["modes"].items()) {
    // Without an anchor the absolute frame is unobservable: the swarm-frame error is the one
    // to read, so it gets a column (issue 3).
    bool anchored = false;
    for (const auto& [id, robot] : entry["robots"].items()) anchored |= robot.value("anchor", false);
    for (const auto& [id, robot] : entry["robots"].items()) {
      const std::string name = id + (robot.value("anchor", false) ? "*" : "");
      std::snprintf(line, sizeof(line), "%-13s %6s %9s %9s %9s %10s %8s %8s", mode.c_str(),
                    name.c_str(), Cell(robot["peak_m"], "%.3f").c_str(),
                    Cell(robot["rmse_m"], "%.3f").c_str(), Cell(robot["final_m"], "%.3f").c_str(),
                    Cell(robot["heading_rmse_rad"], "%.4f").c_str(),
                    Cell(robot["nees_mean"], "%.2f").c_str(),
                    Cell(robot.value("eta_percent", nlohmann::ordered_json()), "%.1f").c_str());
      table += line;
      if (!anchored) {
        table += "   relative rmse " +
                 Cell(robot.value("relative_rmse_m", nlohmann::ordered_json()), "%.3f") + " m";
      }
      table += "\n";
    }
    std::string band = "-";
    if (entry["nees_band"].is_array()) {
      char text[48];
      std::snprintf(text, sizeof(text), "band [%.2f, %.2f]", entry["nees_band"][0].get<double>(),
                    entry["nees_band"][1].get<double>());
      band = text;
    }
    std::snprintf(line, sizeof(line), "%-13s %6s %9s %9s %9s %10s %8s %8s   (%s s wall; NEES %s)\n",
                  mode.c_str(), "worst", Cell(entry["peak_m"], "%.3f").c_str(), "", "", "",
                  Cell(entry["nees_mean"], "%.2f").c_str(), Cell(entry["eta_percent"], "%.1f").c_str(),
                  Cell(entry["wall_s"], "%.1f").c_str(), band.c_str());
    table += line;
    const std::optional<Mode> parsed = ParseMode(mode);
    const bool greedy = parsed && IsGreedy(*parsed);
    if (greedy && entry.contains("comms") && entry["comms"].value("sent", int64_t{0}) > 0) {
      const auto& c = entry["comms"];
      const int64_t sent = c.value("sent", int64_t{0});
      std::snprintf(line, sizeof(line),
                    "%-13s comms: %lld sent, %lld dropped (%.1f %%), %lld delayed, %lld late fused, "
                    "%lld too old\n",
                    mode.c_str(), static_cast<long long>(sent),
                    static_cast<long long>(c.value("dropped", int64_t{0})),
                    100.0 * static_cast<double>(c.value("dropped", int64_t{0})) / static_cast<double>(sent),
                    static_cast<long long>(c.value("delayed", int64_t{0})),
                    static_cast<long long>(c.value("late_fused", int64_t{0})),
                    static_cast<long long>(c.value("too_old", int64_t{0})));
      table += line;
    }
  }
  return table;
}

}  // namespace swarm::launcher
