// mrclam_fit: fits the noise models of an MR.CLAM dataset from its own truth and residuals on
// the first part of the data, then runs the project's filters on it offline (no DDS) and scores
// them on the rest against the Vicon truth. Prints the fitted parameters, how they were
// obtained, and a table per mode.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "common/datasets/mrclam_dataset.h"
#include "common/process/exit_codes.h"
#include "common/process/flags.h"
#include "tools/mrclam_fit/filter_runs.h"
#include "tools/mrclam_fit/noise_fit.h"
#include "tools/mrclam_fit/truth_track.h"

namespace {

void PrintFit(const swarm::tools::FittedNoise& fit) {
  const auto& v = fit.velocity;
  const auto& c = fit.camera;
  std::printf("fitted parameters\n");
  std::printf("  velocity odometry: v_gain %.4f w_gain %.4f delay %.2f s\n", v.v_gain, v.w_gain,
              fit.odometry_delay_s);
  std::printf("    sigma_v = %.4f |v| + %.4f  [m/s per sqrt(Hz)]\n", v.v_fraction, v.v_floor);
  std::printf("    sigma_w = %.4f |w| + %.4f  [rad/s per sqrt(Hz)]\n", v.w_fraction, v.w_floor);
  std::printf("  camera: range bias %.4f + %.4f b + %.4f b^2 m, robot targets +%.4f m\n", c.c0,
              c.c1, c.c2, c.robot_offset_m);
  std::printf(
      "    sigma_range = %.4f + %.4f * range m, sigma_bearing %.4f rad; variances x %.2f (range), "
      "x %.2f (bearing)\n",
      c.sigma_range_m, c.sigma_range_per_m, c.sigma_bearing_rad, c.range_inflation,
      c.bearing_inflation);
  std::printf("  outlier rate %.2f %%\n", 100.0 * fit.outlier_rate);
  std::printf("how\n");
  for (const std::string& note : fit.notes) std::printf("  %s\n", note.c_str());
}

void PrintResiduals(const char* label, const swarm::tools::ResidualSummary& s) {
  std::printf(
      "  %-22s n %6d  outliers %5d  range bias %+.4f m sigma %.4f m  bearing bias %+.4f rad "
      "sigma %.4f rad  NIS r %.2f b %.2f\n",
      label, s.count, s.outliers, s.range_bias_m, s.range_sigma_m, s.bearing_bias_rad,
      s.bearing_sigma_rad, s.range_nis, s.bearing_nis);
}

}  // namespace

int main(int argc, char** argv) {
  std::string dataset_path;
  double fit_fraction = 0.5;
  double window_s = 1.0;
  double gate = 0.99;
  double inflation = 0.0;
  bool no_calibration = false;
  bool fit_last = false;
  swarm::FlagSet flags("mrclam_fit",
                       "Fit noise models on an MR.CLAM dataset and score the project's filters "
                       "on it, offline.");
  flags.Add("--dataset", &dataset_path, "unpacked MRCLAM_DatasetN folder (required)");
  flags.Add("--fit-fraction", &fit_fraction,
            "fit on this first fraction of the truth's time span, score on the rest (0, 1)");
  flags.Add("--window", &window_s, "odometry fit window [s] (> 0)");
  flags.Add("--gate", &gate, "chi-square gate probability of every update (0, 1]");
  flags.Add("--inflation", &inflation,
            "measurement variance inflation; 0: the fitted (1 + rho) / (1 - rho)");
  flags.Add("--no-calibration", &no_calibration,
            "use the odometry sigmas of the residual fit as they are (no NEES calibration)");
  flags.Add("--fit-last", &fit_last,
            "fit on the last --fit-fraction of the truth's span and score on the part before it");
  if (const auto code = flags.ParseOrExitCode(argc, argv)) return *code;
  if (dataset_path.empty()) {
    std::fprintf(stderr, "mrclam_fit: --dataset is required (the unpacked MRCLAM_DatasetN folder)\n");
    return swarm::kExitBadInput;
  }
  if (!(fit_fraction > 0 && fit_fraction < 1) || !(window_s > 0) || !(gate > 0 && gate <= 1) ||
      !(inflation >= 0)) {
    std::fprintf(stderr,
                 "mrclam_fit: --fit-fraction in (0, 1), --window > 0, --gate in (0, 1], "
                 "--inflation >= 0\n");
    return swarm::kExitBadInput;
  }
  const swarm::datasets::MrclamLoadResult loaded = swarm::datasets::LoadMrclamDataset(dataset_path);
  if (!loaded.dataset) {
    std::fprintf(stderr, "mrclam_fit: %s\n", loaded.error.c_str());
    return swarm::kExitBadInput;
  }
  const swarm::datasets::MrclamDataset& dataset = *loaded.dataset;
  std::vector<swarm::tools::TruthTrack> truth;
  double truth_begin = 1e300, truth_end = -1e300;
  for (const auto& robot : dataset.robots) {
    truth.emplace_back(&robot.truth);
    truth_begin = std::min(truth_begin, truth.back().begin_s());
    truth_end = std::max(truth_end, truth.back().end_s());
  }
  const double t0 = dataset.start_time_s();
  // Fit on [fit_begin, fit_end), score on [score_begin, score_end).
  const double span = truth_end - truth_begin;
  const double split = fit_last ? truth_end - fit_fraction * span : truth_begin + fit_fraction * span;
  const double fit_begin = fit_last ? split : truth_begin;
  const double fit_end = fit_last ? truth_end : split;
  const double score_begin = fit_last ? truth_begin : split;
  const double score_end = fit_last ? split : truth_end;
  std::printf("dataset %s: %zu robots, %zu landmarks\n", dataset_path.c_str(),
              dataset.robots.size(), dataset.landmarks.size());
  for (const auto& robot : dataset.robots) {
    std::printf(
        "  robot %d: %zu odometry (%.1f..%.1f s), %zu measurements, %d unknown barcodes, truth "
        "%.1f..%.1f s, %d rows out of order\n",
        robot.subject, robot.odometry.size(), robot.odometry.front().t_s - t0,
        robot.odometry.back().t_s - t0, robot.measurements.size(), robot.unknown_barcode_count(),
        robot.truth.front().t_s - t0, robot.truth.back().t_s - t0, robot.out_of_order_rows);
  }
  std::printf("times relative to %.3f (the first sample); fit on %.1f..%.1f s, score on "
              "%.1f..%.1f s (where each robot's truth exists)\n",
              t0, fit_begin - t0, fit_end - t0, score_begin - t0, score_end - t0);

  swarm::tools::FitInput fit_input{&dataset, truth, fit_begin, fit_end, window_s};
  swarm::tools::FittedNoise fit = swarm::tools::FitNoise(fit_input);
  if (inflation > 0) {
    fit.camera.range_inflation = inflation;
    fit.camera.bearing_inflation = inflation;
  }

  swarm::tools::RunOptions options;
  options.gate_probability = gate;
  if (!no_calibration) {
    options.noise = fit;
    options.score_begin_s = fit_begin;
    options.score_end_s = fit_end;
    const swarm::tools::OdometryScales scales =
        swarm::tools::CalibrateOdometryScales(dataset, truth, options);
    fit.velocity.v_fraction *= scales.travel;
    fit.velocity.v_floor *= scales.travel;
    fit.velocity.w_fraction *= scales.turn;
    fit.velocity.w_floor *= scales.turn;
    char line[400];
    std::snprintf(line, sizeof(line),
                  "odometry sigmas calibrated on the fit part (%d landmarks-only runs): travel x "
                  "%.2f, turn x %.2f, so that its position NEES %.2f -> %.2f (2 dof) and heading "
                  "NEES %.2f -> %.2f (1 dof); position RMSE %.3f -> %.3f m",
                  scales.runs, scales.travel, scales.turn, scales.before.position_nees,
                  scales.after.position_nees, scales.before.heading_nees,
                  scales.after.heading_nees, scales.before.average_position_rmse_m,
                  scales.after.average_position_rmse_m);
    fit.notes.push_back(line);
  }
  PrintFit(fit);
  swarm::tools::FitInput eval_input{&dataset, truth, score_begin, score_end, window_s};
  std::printf("camera residuals under the fitted model (NIS without inflation; 1 is honest)\n");
  PrintResiduals("fit half, landmarks", swarm::tools::SummarizeResiduals(fit_input, fit.camera, false));
  PrintResiduals("fit half, robots", swarm::tools::SummarizeResiduals(fit_input, fit.camera, true));
  PrintResiduals("score half, landmarks",
                 swarm::tools::SummarizeResiduals(eval_input, fit.camera, false));
  PrintResiduals("score half, robots", swarm::tools::SummarizeResiduals(eval_input, fit.camera, true));

  options.noise = fit;
  options.score_begin_s = score_begin;
  options.score_end_s = score_end;
  std::printf("\n%-13s %9s %9s %7s %7s %7s %7s %7s %7s %5s   per robot position RMSE [m]\n",
              "mode", "pos RMSE", "head RMSE", "NEES", "NEESxy", "NEESth", "NEESmed", "fused",
              "gated", "rej.");
  for (const swarm::tools::RunMode mode :
       {swarm::tools::RunMode::kOdometry, swarm::tools::RunMode::kLandmarks,
        swarm::tools::RunMode::kGreedyNaive, swarm::tools::RunMode::kGreedyCi,
        swarm::tools::RunMode::kCentralized}) {
    const swarm::tools::RunResult r = swarm::tools::RunFilter(dataset, truth, mode, options);
    std::printf("%-13s %7.3f m %5.3f rad %7.2f %7.2f %7.2f %7.2f %7ld %7ld %5ld  ",
                swarm::tools::RunModeName(mode), r.average_position_rmse_m,
                r.average_heading_rmse_rad, r.mean_nees, r.position_nees, r.heading_nees,
                r.median_nees, r.fused, r.gated, r.rejected);
    for (const auto& robot : r.robots) std::printf(" %d:%.3f", robot.subject, robot.position_rmse_m);
    std::printf("\n");
    std::fflush(stdout);
  }
  return swarm::kExitOk;
}
