#pragma once

#include <string>
#include <vector>

#include "agent/core/estimation/motion_model.h"
#include "common/datasets/mrclam_dataset.h"
#include "tools/mrclam_fit/truth_track.h"

namespace swarm::tools {

// The camera's model as fitted: a range bias that depends on the bearing (and an extra offset
// for robot targets, whose barcode sits on the robot's cylinder, not at its centre), and
// Gaussian noise whose range sigma grows with the range.
//   range_corrected = range - (c0 + c1 b + c2 b^2) - (target is a robot ? robot_offset : 0)
//   sigma_range = sigma_range_m + sigma_range_per_m * range,  sigma_bearing constant
// `range_inflation`, `bearing_inflation` multiply the variances: consecutive errors on one
// target are correlated, so the per-sighting sigma overstates what n sightings tell;
// (1 + rho) / (1 - rho) from the lag-one correlation rho of consecutive residuals on one target,
// per component.
struct CameraModel {
  double c0 = 0;
  double c1 = 0;
  double c2 = 0;
  double robot_offset_m = 0;
  double sigma_range_m = 0.1;
  double sigma_range_per_m = 0;
  double sigma_bearing_rad = 0.05;
  double range_inflation = 1;
  double bearing_inflation = 1;

  double CorrectedRange(double range_m, double bearing_rad, bool robot_target) const;
  double RangeSigma(double range_m) const;
};

struct FittedNoise {
  estimation::VelocityNoiseOptions velocity;
  double odometry_delay_s = 0;  // the robots move this long after their commands' stamps
  CameraModel camera;
  // What the fit saw, for the report.
  double outlier_rate = 0;          // residuals beyond 5 robust sigmas, landmarks and robots
  double residual_correlation = 0;  // lag-one correlation of consecutive range residuals
  std::vector<double> clock_offset_s;  // per robot: time shift of its camera best matching truth
  std::vector<std::string> notes;   // how each number was obtained, printed by the tool
};

// Everything one fit needs: the data, each robot's truth and the time window [begin, end)
// fitted on.
struct FitInput {
  const datasets::MrclamDataset* dataset = nullptr;
  std::vector<TruthTrack> truth;  // per robot, in dataset.robots order
  double begin_s = 0;
  double end_s = 0;
  double window_s = 1.0;  // odometry windows: the truth's travel and turn over this long
};

FittedNoise FitNoise(const FitInput& input);

// Range and bearing residuals of every measurement in [begin_s, end_s) against truth and the
// survey, under `camera` (its bias correction applied), as robust statistics: for the fit
// report and to check the fit on the other half.
struct ResidualSummary {
  int count = 0;
  int outliers = 0;
  double range_bias_m = 0;      // median
  double range_sigma_m = 0;     // 1.4826 MAD
  double bearing_bias_rad = 0;
  double bearing_sigma_rad = 0;
  double range_nis = 0;  // mean e_r^2 / sigma_r^2 of the inliers under the model (no inflation)
  double bearing_nis = 0;
};
ResidualSummary SummarizeResiduals(const FitInput& input, const CameraModel& camera,
                                   bool robot_targets);

}  // namespace swarm::tools
