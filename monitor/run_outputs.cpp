#include "monitor/run_outputs.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/io/png_writer.h"

namespace swarm::monitor {
namespace {

// JSON has no NaN: a figure that could not be computed is null.
nlohmann::ordered_json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

}  // namespace

std::string WriteErrorLog(const std::string& directory, const std::vector<ErrorRow>& rows) {
  const std::string path = directory + "/errors.csv";
  std::ofstream out(path);
  out << "time_s,robot,true_x_m,true_y_m,true_theta_rad,est_x_m,est_y_m,est_theta_rad,"
         "position_error_m,heading_error_rad,cov_trace,nees\n";
  char line[512];
  for (const ErrorRow& r : rows) {
    std::snprintf(line, sizeof(line), "%.3f,%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.6g,%.6g\n",
                  r.time_s, r.robot_id, r.truth[0], r.truth[1], r.truth[2], r.estimate[0],
                  r.estimate[1], r.estimate[2], r.position_error_m, r.heading_error_rad,
                  r.covariance_trace, r.nees);
    out << line;
  }
  if (!out) return path + ": cannot write error log";
  return "";
}

std::string WriteMetrics(const std::string& directory, const TrialFacts& facts,
                         const std::map<int, RobotErrorStats>& stats) {
  nlohmann::ordered_json robots = nlohmann::ordered_json::object();
  for (const auto& [id, s] : stats) {
    robots[std::to_string(id)] = {
        {"peak_m", NumberOrNull(s.peak_m)},
        {"rmse_m", NumberOrNull(s.rmse_m)},
        {"relative_rmse_m", NumberOrNull(s.relative_rmse_m)},
        {"final_m", NumberOrNull(s.final_m)},
        {"heading_rmse_rad", NumberOrNull(s.heading_rmse_rad)},
        {"nees_mean", NumberOrNull(s.nees_mean)},
        {"position_nees_mean", NumberOrNull(s.position_nees_mean)},
        {"heading_nees_mean", NumberOrNull(s.heading_nees_mean)},
        {"nees_effective_samples", NumberOrNull(s.nees_effective_samples)},
        {"anchor", facts.anchor.count(id) ? facts.anchor.at(id) : false},
        {"samples", s.samples},
        {"unscored_samples", s.unscored_samples},
        {"fused", s.fused},
        {"gated", s.gated},
        {"rejected", s.rejected},
        {"last_step", facts.last_estimate_step.count(id) ? facts.last_estimate_step.at(id) : -1},
    };
  }
  const nlohmann::ordered_json metrics = {
      {"scenario", facts.scenario}, {"mode", facts.mode},
      {"seed", facts.seed},         {"duration_s", facts.duration_s},
      {"steps", facts.final_step},  {"sim_time_s", facts.sim_time_s},
      {"wall_s", facts.wall_s},     {"robots", robots},
  };
  const std::string path = directory + "/metrics.json";
  std::ofstream out(path);
  out << metrics.dump(2) << "\n";
  if (!out) return path + ": cannot write metrics";
  return "";
}

std::string WriteMapPng(const std::string& directory, int robot_id, const ReceivedMap& map) {
  std::vector<uint8_t> pixels(map.confidence.size(), 255);
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const uint8_t confidence = map.confidence[static_cast<size_t>(y) * map.width + x];
      // Image rows run top-down, grid rows bottom-up.
      const size_t pixel = static_cast<size_t>(map.height - 1 - y) * map.width + x;
      pixels[pixel] = confidence >= map.occupied_threshold ? 0 : (confidence > 0 ? 200 : 255);
    }
  }
  const std::string path = directory + "/map_robot_" + std::to_string(robot_id) + ".png";
  std::string error;
  if (!io::WriteGrayscalePng(path, map.width, map.height, pixels, &error)) return error;
  return "";
}

}  // namespace swarm::monitor
