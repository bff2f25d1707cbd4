#include "tools/mrclam_fit/noise_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>
#include <utility>

#include "common/geometry/angle.h"

namespace swarm::tools {
namespace {

std::string Format(const char* format, double a, double b = 0, double c = 0, double d = 0,
                   double e = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), format, a, b, c, d, e);
  return buffer;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  return values[mid];
}

// 1.4826 times the median absolute deviation from `center`: a Gaussian's sigma, robust.
double RobustSigma(const std::vector<double>& values, double center) {
  std::vector<double> deviation;
  deviation.reserve(values.size());
  for (double v : values) deviation.push_back(std::abs(v - center));
  return 1.4826 * Median(deviation);
}

// Zero-order hold of a robot's commands, integrated: travel and turn since its first command,
// the command stamped s acting from s + delay.
class CommandIntegral {
 public:
  CommandIntegral(const std::vector<datasets::OdometrySample>& odometry, double delay_s)
      : odometry_(odometry), delay_s_(delay_s) {
    travel_.resize(odometry.size(), 0.0);
    turn_.resize(odometry.size(), 0.0);
    for (size_t i = 1; i < odometry.size(); ++i) {
      const double dt = odometry[i].t_s - odometry[i - 1].t_s;
      travel_[i] = travel_[i - 1] + odometry[i - 1].v_mps * dt;
      turn_[i] = turn_[i - 1] + odometry[i - 1].w_radps * dt;
    }
  }
  // (travel [m], turn [rad]) commanded over [t0, t1].
  std::pair<double, double> Over(double t0, double t1) const {
    const auto a = At(t0 - delay_s_);
    const auto b = At(t1 - delay_s_);
    return {b.first - a.first, b.second - a.second};
  }

 private:
  std::pair<double, double> At(double t) const {
    if (odometry_.empty() || t <= odometry_.front().t_s) return {0.0, 0.0};
    const auto after = std::upper_bound(
        odometry_.begin(), odometry_.end(), t,
        [](double time, const datasets::OdometrySample& s) { return time < s.t_s; });
    const size_t i = static_cast<size_t>(after - odometry_.begin()) - 1;
    // After the last command the robot is taken to stand still.
    if (after == odometry_.end()) return {travel_[i], turn_[i]};
    const double dt = t - odometry_[i].t_s;
    return {travel_[i] + odometry_[i].v_mps * dt, turn_[i] + odometry_[i].w_radps * dt};
  }

  const std::vector<datasets::OdometrySample>& odometry_;
  double delay_s_;
  std::vector<double> travel_;
  std::vector<double> turn_;
};

// One odometry window: what the commands said and what the truth did.
struct OdometryWindow {
  double commanded_travel = 0;
  double commanded_turn = 0;
  double true_travel = 0;
  double true_turn = 0;
};

double Sinc(double u) { return std::abs(u) < 1e-6 ? 1.0 : std::sin(u) / u; }

std::vector<OdometryWindow> Windows(const FitInput& input, double window_s, double delay_s) {
  std::vector<OdometryWindow> windows;
  for (size_t r = 0; r < input.dataset->robots.size(); ++r) {
    const CommandIntegral commands(input.dataset->robots[r].odometry, delay_s);
    for (double t = input.begin_s; t + window_s <= input.end_s; t += window_s) {
      const auto p0 = input.truth[r].At(t);
      const auto p1 = input.truth[r].At(t + window_s);
      if (!p0 || !p1) continue;
      OdometryWindow w;
      std::tie(w.commanded_travel, w.commanded_turn) = commands.Over(t, t + window_s);
      w.true_turn = WrapAngle((*p1)[kTheta] - (*p0)[kTheta]);
      const double mid = (*p0)[kTheta] + 0.5 * w.true_turn;
      const double chord =
          ((*p1)[kX] - (*p0)[kX]) * std::cos(mid) + ((*p1)[kY] - (*p0)[kY]) * std::sin(mid);
      w.true_travel = chord / Sinc(0.5 * w.true_turn);
      windows.push_back(w);
    }
  }
  return windows;
}

// Least squares of sigma = a * x + b over bins (x, sigma, weight), a, b >= 0.
std::pair<double, double> FitLine(const std::vector<std::array<double, 3>>& bins) {
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [x, y, w] : bins) {
    sw += w;
    sx += w * x;
    sy += w * y;
    sxx += w * x * x;
    sxy += w * x * y;
  }
  if (sw <= 0) return {0.0, 0.0};
  const double det = sw * sxx - sx * sx;
  double a = det > 1e-12 ? (sw * sxy - sx * sy) / det : 0.0;
  double b = (sy - a * sx) / sw;
  if (a < 0) {
    a = 0;
    b = sy / sw;
  } else if (b < 0) {
    b = 0;
    a = sxx > 0 ? sxy / sxx : 0.0;
  }
  return {a, b};
}

// Per bin of |x| (edges ascending): (mean |x|, rms(e) / sqrt(window), count).
std::vector<std::array<double, 3>> SigmaBins(const std::vector<std::pair<double, double>>& x_e,
                                             const std::vector<double>& edges, double window_s) {
  std::vector<std::array<double, 3>> bins;
  for (size_t k = 0; k + 1 < edges.size(); ++k) {
    double sum_x = 0, sum_e2 = 0;
    int n = 0;
    for (const auto& [x, e] : x_e) {
      if (x < edges[k] || x >= edges[k + 1]) continue;
      sum_x += x;
      sum_e2 += e * e;
      ++n;
    }
    if (n < 20) continue;
    bins.push_back({sum_x / n, std::sqrt(sum_e2 / n / window_s), static_cast<double>(n)});
  }
  return bins;
}

// A measurement against the truth: residuals and what they depend on.
struct Residual {
  int robot = 0;     // index into dataset.robots
  int target = 0;    // subject
  bool robot_target = false;
  double t_s = 0;
  double range_m = 0;    // measured
  double bearing_rad = 0;
  double e_range = 0;    // measured - true (bias correction not applied)
  double e_bearing = 0;
};

std::vector<Residual> Residuals(const FitInput& input, const std::vector<double>& clock_offset_s) {
  std::vector<Residual> residuals;
  const datasets::MrclamDataset& data = *input.dataset;
  for (size_t r = 0; r < data.robots.size(); ++r) {
    const double offset = clock_offset_s.empty() ? 0.0 : clock_offset_s[r];
    for (const datasets::MeasurementSample& m : data.robots[r].measurements) {
      if (m.t_s < input.begin_s || m.t_s >= input.end_s) continue;
      const auto me = input.truth[r].At(m.t_s + offset);
      if (!me) continue;
      Eigen::Vector2d target;
      bool robot_target = false;
      if (const datasets::LandmarkSurvey* landmark = data.landmark(m.subject)) {
        target = Eigen::Vector2d(landmark->x_m, landmark->y_m);
      } else {
        size_t s = 0;
        while (s < data.robots.size() && data.robots[s].subject != m.subject) ++s;
        if (s == data.robots.size() || s == r) continue;
        const auto other = input.truth[s].At(m.t_s + offset);
        if (!other) continue;
        target = other->head<2>();
        robot_target = true;
      }
      const Eigen::Vector2d delta = target - me->head<2>();
      Residual e;
      e.robot = static_cast<int>(r);
      e.target = m.subject;
      e.robot_target = robot_target;
      e.t_s = m.t_s;
      e.range_m = m.range_m;
      e.bearing_rad = m.bearing_rad;
      e.e_range = m.range_m - delta.norm();
      e.e_bearing = WrapAngle(m.bearing_rad - (std::atan2(delta.y(), delta.x()) - (*me)[kTheta]));
      residuals.push_back(e);
    }
  }
  return residuals;
}

}  // namespace

double CameraModel::CorrectedRange(double range_m, double bearing_rad, bool robot_target) const {
  return range_m - (c0 + c1 * bearing_rad + c2 * bearing_rad * bearing_rad) -
         (robot_target ? robot_offset_m : 0.0);
}

double CameraModel::RangeSigma(double range_m) const {
  return sigma_range_m + sigma_range_per_m * range_m;
}

FittedNoise FitNoise(const FitInput& input) {
  FittedNoise fit;
  const double T = input.window_s;

  // (1) Command delay: the shift of the commands' turn that best matches the truth's turn.
  {
    double best_delay = 0, best_sse = std::numeric_limits<double>::infinity();
    for (double delay = 0.0; delay <= 0.6001; delay += 0.02) {
      double sse = 0;
      for (const OdometryWindow& w : Windows(input, 0.5, delay)) {
        sse += std::pow(w.true_turn - w.commanded_turn, 2);
      }
      if (sse < best_sse) {
        best_sse = sse;
        best_delay = delay;
      }
    }
    fit.odometry_delay_s = best_delay;
    fit.notes.push_back(Format(
        "odometry delay %.2f s: the shift (0..0.6 s, 0.02 s steps) of the commands that best "
        "matches the truth's turn over 0.5 s windows",
        best_delay));
  }

  // (2) Gains and noise of the commands over windows of T.
  const std::vector<OdometryWindow> windows = Windows(input, T, fit.odometry_delay_s);
  double dd = 0, dt = 0, aa = 0, at = 0;
  for (const OdometryWindow& w : windows) {
    dd += w.commanded_travel * w.commanded_travel;
    dt += w.commanded_travel * w.true_travel;
    aa += w.commanded_turn * w.commanded_turn;
    at += w.commanded_turn * w.true_turn;
  }
  fit.velocity.v_gain = dd > 0 ? dt / dd : 1.0;
  fit.velocity.w_gain = aa > 0 ? at / aa : 1.0;
  std::vector<std::pair<double, double>> by_v, by_w;
  for (const OdometryWindow& w : windows) {
    by_v.emplace_back(std::abs(w.commanded_travel) / T,
                      w.true_travel - fit.velocity.v_gain * w.commanded_travel);
    by_w.emplace_back(std::abs(w.commanded_turn) / T,
                      w.true_turn - fit.velocity.w_gain * w.commanded_turn);
  }
  const auto v_bins = SigmaBins(by_v, {0.0, 0.005, 0.04, 0.075, 0.1, 0.15, 1.0}, T);
  const auto w_bins = SigmaBins(by_w, {0.0, 0.02, 0.1, 0.2, 0.3, 0.5, 1.0, 5.0}, T);
  std::tie(fit.velocity.v_fraction, fit.velocity.v_floor) = FitLine(v_bins);
  std::tie(fit.velocity.w_fraction, fit.velocity.w_floor) = FitLine(w_bins);
  fit.velocity.w_per_v = 0;
  fit.notes.push_back(Format(
      "velocity gains v %.4f, w %.4f: least squares of the truth's travel and turn on the "
      "commanded ones, %.0f windows of %.1f s",
      fit.velocity.v_gain, fit.velocity.w_gain, static_cast<double>(windows.size()), T));
  std::string v_table = "  travel error by |v| (|v| m/s, sigma m/sqrt(s), n):";
  for (const auto& [x, s, n] : v_bins) v_table += Format(" (%.3f, %.4f, %.0f)", x, s, n);
  std::string w_table = "  turn error by |w| (|w| rad/s, sigma rad/sqrt(s), n):";
  for (const auto& [x, s, n] : w_bins) w_table += Format(" (%.3f, %.4f, %.0f)", x, s, n);
  fit.notes.push_back(v_table);
  fit.notes.push_back(w_table);
  // How the error grows with the window: white velocity noise keeps sigma flat; a bias
  // makes it grow as sqrt(window).
  std::string scaling = "  rms error / sqrt(window) by window (s: travel, turn):";
  for (double window : {0.25, 1.0, 4.0}) {
    double e_d = 0, e_a = 0;
    const auto ws = Windows(input, window, fit.odometry_delay_s);
    for (const OdometryWindow& w : ws) {
      e_d += std::pow(w.true_travel - fit.velocity.v_gain * w.commanded_travel, 2);
      e_a += std::pow(w.true_turn - fit.velocity.w_gain * w.commanded_turn, 2);
    }
    const double n = std::max<double>(1.0, static_cast<double>(ws.size()));
    scaling += Format(" %.2f: %.4f, %.4f;", window, std::sqrt(e_d / n / window),
                      std::sqrt(e_a / n / window));
  }
  fit.notes.push_back(scaling);

  // (3) Camera: robust centre and spread, outliers beyond 5 robust sigmas, then the bias
  // polynomial in bearing and the range-dependent sigma on the inliers.
  const std::vector<Residual> residuals = Residuals(input, {});
  std::vector<double> e_r, e_b;
  for (const Residual& e : residuals) {
    if (e.robot_target) continue;
    e_r.push_back(e.e_range);
    e_b.push_back(e.e_bearing);
  }
  const double med_r = Median(e_r), med_b = Median(e_b);
  const double mad_r = RobustSigma(e_r, med_r), mad_b = RobustSigma(e_b, med_b);
  auto inlier = [&](const Residual& e, double range_center) {
    return std::abs(e.e_range - range_center) <= 5 * mad_r &&
           std::abs(e.e_bearing - med_b) <= 5 * mad_b;
  };
  int outliers = 0;
  // Bias in bearing: normal equations of e_r = c0 + c1 b + c2 b^2 on landmark inliers.
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (const Residual& e : residuals) {
    if (e.robot_target) continue;
    if (!inlier(e, med_r)) {
      ++outliers;
      continue;
    }
    const Eigen::Vector3d a(1.0, e.bearing_rad, e.bearing_rad * e.bearing_rad);
    AtA += a * a.transpose();
    Atb += a * e.e_range;
  }
  const Eigen::Vector3d c = AtA.ldlt().solve(Atb);
  fit.camera.c0 = c[0];
  fit.camera.c1 = c[1];
  fit.camera.c2 = c[2];
  // Robots' extra offset: median of their corrected residuals.
  std::vector<double> robot_e;
  for (const Residual& e : residuals) {
    if (!e.robot_target) continue;
    robot_e.push_back(fit.camera.CorrectedRange(e.range_m, e.bearing_rad, false) -
                      (e.range_m - e.e_range));
  }
  fit.camera.robot_offset_m = Median(robot_e);
  int robot_outliers = 0;
  for (const Residual& e : residuals) {
    if (e.robot_target && !inlier(e, med_r + fit.camera.robot_offset_m)) ++robot_outliers;
  }
  fit.outlier_rate = residuals.empty() ? 0.0
                                       : static_cast<double>(outliers + robot_outliers) /
                                             static_cast<double>(residuals.size());

  // Sigmas on the inliers (landmarks and robots), after the bias correction.
  std::vector<std::pair<double, double>> by_range;
  std::vector<double> bearing_inliers;
  for (const Residual& e : residuals) {
    const double center = med_r + (e.robot_target ? fit.camera.robot_offset_m : 0.0);
    if (!inlier(e, center)) continue;
    const double corrected =
        fit.camera.CorrectedRange(e.range_m, e.bearing_rad, e.robot_target) -
        (e.range_m - e.e_range);
    by_range.emplace_back(e.range_m, corrected);
    bearing_inliers.push_back(e.e_bearing);
  }
  const auto range_bins = SigmaBins(by_range, {0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 20.0}, 1.0);
  std::tie(fit.camera.sigma_range_per_m, fit.camera.sigma_range_m) = FitLine(range_bins);
  double sum_b2 = 0;
  const double center_b = Median(bearing_inliers);
  for (double b : bearing_inliers) sum_b2 += (b - center_b) * (b - center_b);
  fit.camera.sigma_bearing_rad =
      std::sqrt(sum_b2 / std::max<double>(1.0, static_cast<double>(bearing_inliers.size())));
  fit.notes.push_back(Format(
      "camera: %.0f residuals vs truth + survey; outliers (beyond 5 robust sigmas: %.3f m, "
      "%.4f rad) %.2f %%",
      static_cast<double>(residuals.size()), mad_r, mad_b, 100.0 * fit.outlier_rate));
  fit.notes.push_back(Format(
      "  range bias on landmarks c0 + c1 b + c2 b^2: %.4f m, %.4f m/rad, %.4f m/rad^2 (least "
      "squares on inliers); robot targets %.4f m more (median)",
      c[0], c[1], c[2], fit.camera.robot_offset_m));
  std::string range_table = "  range residual rms by range (m, sigma m, n):";
  for (const auto& [x, s, n] : range_bins) range_table += Format(" (%.1f, %.4f, %.0f)", x, s, n);
  fit.notes.push_back(range_table);
  fit.notes.push_back(Format("  bearing median %.4f rad, rms about it %.4f rad", center_b,
                             fit.camera.sigma_bearing_rad));

  // (4) Correlation of consecutive residuals on one target (same robot, < 1 s apart).
  {
    double s01 = 0, s00 = 0, s11 = 0, b01 = 0, b00 = 0, b11 = 0;
    int pairs = 0;
    for (size_t i = 1; i < residuals.size(); ++i) {
      for (size_t j = i; j-- > 0 && residuals[i].t_s - residuals[j].t_s < 1.0;) {
        const Residual& a = residuals[j];
        const Residual& b = residuals[i];
        if (a.robot != b.robot || a.target != b.target || a.t_s == b.t_s) continue;
        const double ca = med_r + (a.robot_target ? fit.camera.robot_offset_m : 0.0);
        const double cb = med_r + (b.robot_target ? fit.camera.robot_offset_m : 0.0);
        if (!inlier(a, ca) || !inlier(b, cb)) break;
        const double ra = fit.camera.CorrectedRange(a.range_m, a.bearing_rad, a.robot_target) -
                          (a.range_m - a.e_range);
        const double rb = fit.camera.CorrectedRange(b.range_m, b.bearing_rad, b.robot_target) -
                          (b.range_m - b.e_range);
        s01 += ra * rb;
        s00 += ra * ra;
        s11 += rb * rb;
        b01 += (a.e_bearing - center_b) * (b.e_bearing - center_b);
        b00 += std::pow(a.e_bearing - center_b, 2);
        b11 += std::pow(b.e_bearing - center_b, 2);
        ++pairs;
        break;  // the latest earlier sighting of that target only
      }
    }
    const double rho_r = s00 > 0 && s11 > 0 ? s01 / std::sqrt(s00 * s11) : 0.0;
    const double rho_b = b00 > 0 && b11 > 0 ? b01 / std::sqrt(b00 * b11) : 0.0;
    fit.residual_correlation = rho_r;
    const double clamped_r = std::clamp(rho_r, 0.0, 0.95);
    const double clamped_b = std::clamp(rho_b, 0.0, 0.95);
    fit.camera.range_inflation = (1 + clamped_r) / (1 - clamped_r);
    fit.camera.bearing_inflation = (1 + clamped_b) / (1 - clamped_b);
    fit.notes.push_back(Format(
        "  lag-one correlation of consecutive residuals on one target (%.0f pairs): range %.2f, "
        "bearing %.2f; variances inflated by (1 + rho) / (1 - rho): range %.2f, bearing %.2f",
        pairs, rho_r, rho_b, fit.camera.range_inflation, fit.camera.bearing_inflation));
  }

  // (5) Clocks: per robot, the shift of its stamps against the Vicon's that minimises the
  // bearing residuals of its landmark sightings (the robot turns, so a wrong time shows there).
  fit.clock_offset_s.assign(input.dataset->robots.size(), 0.0);
  std::string clocks = "  camera clock offsets vs Vicon (s, per robot):";
  for (size_t r = 0; r < input.dataset->robots.size(); ++r) {
    double best = 0, best_sse = std::numeric_limits<double>::infinity();
    for (double offset = -1.0; offset <= 1.0001; offset += 0.01) {
      std::vector<double> offsets(input.dataset->robots.size(), 0.0);
      offsets[r] = offset;
      double sse = 0;
      int n = 0;
      FitInput one = input;
      for (const Residual& e : Residuals(one, offsets)) {
        if (e.robot != static_cast<int>(r) || e.robot_target) continue;
        const double d = std::min(std::abs(e.e_bearing - med_b), 5 * mad_b);
        sse += d * d;
        ++n;
      }
      if (n > 0 && sse < best_sse) {
        best_sse = sse;
        best = offset;
      }
    }
    fit.clock_offset_s[r] = best;
    clocks += Format(" %.2f", best);
  }
  fit.notes.push_back(clocks + " (reported, not applied)");
  return fit;
}

ResidualSummary SummarizeResiduals(const FitInput& input, const CameraModel& camera,
                                   bool robot_targets) {
  ResidualSummary summary;
  std::vector<double> e_r, e_b, ranges;
  for (const Residual& e : Residuals(input, {})) {
    if (e.robot_target != robot_targets) continue;
    e_r.push_back(camera.CorrectedRange(e.range_m, e.bearing_rad, e.robot_target) -
                  (e.range_m - e.e_range));
    e_b.push_back(e.e_bearing);
    ranges.push_back(e.range_m);
  }
  summary.count = static_cast<int>(e_r.size());
  summary.range_bias_m = Median(e_r);
  summary.range_sigma_m = RobustSigma(e_r, summary.range_bias_m);
  summary.bearing_bias_rad = Median(e_b);
  summary.bearing_sigma_rad = RobustSigma(e_b, summary.bearing_bias_rad);
  double nis_r = 0, nis_b = 0;
  int inliers = 0;
  for (size_t i = 0; i < e_r.size(); ++i) {
    if (std::abs(e_r[i] - summary.range_bias_m) > 5 * summary.range_sigma_m ||
        std::abs(e_b[i] - summary.bearing_bias_rad) > 5 * summary.bearing_sigma_rad) {
      ++summary.outliers;
      continue;
    }
    nis_r += std::pow(e_r[i] / camera.RangeSigma(ranges[i]), 2);
    nis_b += std::pow(e_b[i] / camera.sigma_bearing_rad, 2);
    ++inliers;
  }
  summary.range_nis = inliers > 0 ? nis_r / inliers : 0.0;
  summary.bearing_nis = inliers > 0 ? nis_b / inliers : 0.0;
  return summary;
}

}  // namespace swarm::tools
