#pragma once

#include <string>
#include <vector>

#include "common/datasets/mrclam_dataset.h"
#include "tools/mrclam_fit/noise_fit.h"
#include "tools/mrclam_fit/truth_track.h"

namespace swarm::tools {

// The project's filters on a recorded dataset, offline and in time order, no DDS:
//   odometry     PoseEkf per robot, predictions only (dead reckoning)
//   landmarks    PoseEkf per robot with its landmark sightings
//   greedy-naive PoseEkf per robot, landmarks, and every robot sighting fused at both ends
//                (detector: "we saw peer", target: "peer saw us") with the other's estimate as
//                if independent
//   greedy-ci    the same, the robot sightings by split covariance intersection (as
//                AgentPipeline does for greedy-ci)
//   centralized  JointPoseEkf over all robots, the landmarks as extra members with their survey
//                covariance (never predicted), every sighting with its true correlations
// Every filter starts at the first truth sample of each robot (as CoLo does), P0 small.
enum class RunMode { kOdometry, kLandmarks, kGreedyNaive, kGreedyCi, kCentralized };
const char* RunModeName(RunMode mode);

struct RunOptions {
  FittedNoise noise;
  double gate_probability = 0.99;
  double score_begin_s = 0;   // score in [begin, end) where truth exists
  double score_end_s = 0;
  double score_period_s = 0.1;  // estimates sampled every this long
  double max_predict_step_s = 0.05;
  double start_sigma_m = 0.01;
  double start_sigma_rad = 0.01;
};

struct RobotScore {
  int subject = 0;
  int samples = 0;
  double position_rmse_m = 0;
  double heading_rmse_rad = 0;
  double mean_nees = 0;  // 3 dof (x, y, theta)
  double position_nees = 0;  // 2 dof, the position block alone
  double heading_nees = 0;   // 1 dof
  double median_nees = 0;    // 3 dof; a chi-square(3) has median 2.37
};

struct RunResult {
  RunMode mode = RunMode::kOdometry;
  std::vector<RobotScore> robots;
  double average_position_rmse_m = 0;  // mean over robots of their RMSE
  double average_heading_rmse_rad = 0;
  double mean_nees = 0;  // mean over robots
  double position_nees = 0;
  double heading_nees = 0;
  double median_nees = 0;
  long fused = 0;     // measurements fused (a robot sighting counts once per end it is fused at)
  long gated = 0;     // failed the chi-square gate
  long rejected = 0;  // invalid (too close, non-finite)
};

// Scale factors of the fitted odometry sigmas (travel: v_fraction, v_floor; turn: w_fraction,
// w_floor) that make the landmarks-only filter consistent where `base` scores (the fit part):
// its position NEES (2 dof) equal to 2 and its heading NEES (1 dof) equal to 1, by alternating
// bisections on the log of each scale in [1/8, 16]. The residual fit sees windows of one
// length; the filter needs the error's growth between its fixes, which correlated velocity
// errors make larger than white noise fitted at that window predicts.
struct OdometryScales {
  double travel = 1;
  double turn = 1;
  RunResult before;  // landmarks-only on the fit part, unscaled
  RunResult after;   // and scaled
  int runs = 0;      // filter runs it took
};
OdometryScales CalibrateOdometryScales(const datasets::MrclamDataset& dataset,
                                       const std::vector<TruthTrack>& truth,
                                       const RunOptions& base);

RunResult RunFilter(const datasets::MrclamDataset& dataset, const std::vector<TruthTrack>& truth,
                    RunMode mode, const RunOptions& options);

}  // namespace swarm::tools
