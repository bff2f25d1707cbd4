#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/datasets/mrclam_dataset.h"
#include "common/geometry/diff_drive.h"

namespace swarm::replay {

// How a recorded dataset is cut into lockstep steps.
struct ReplayOptions {
  double step_s = 0.032;          // > 0
  double start_offset_s = 0.0;    // >= 0, skipped from the dataset's first odometry sample
  double duration_s = 1e12;       // > 0, an upper bound; the dataset's own end may come first
  double max_truth_gap_s = 0.1;   // > 0: interpolate truth only between samples this close
  double min_range_m = 0.1;       // camera readings outside [min, max] are dropped, counted
  double max_range_m = 10.0;
  // Time stamps are the robots' own and lag what they stamp: a command stamped t moves the
  // robot from t + odometry_delay_s, a camera reading stamped t was taken at t -
  // camera_latency_s. Both finite (0: the stamps as recorded).
  double odometry_delay_s = 0.0;
  double camera_latency_s = 0.0;
  // The camera's range bias as a function of the bearing b: c[0] + c[1] b + c[2] b^2, plus
  // robot_range_bias_m for robots; subtracted from each reading (before the range limits).
  double range_bias_m[3] = {0.0, 0.0, 0.0};
  double robot_range_bias_m = 0.0;
};

// One camera reading of a subject, as the robot's driver reported it.
struct ReplaySighting {
  int subject = 0;
  double range_m = 0.0;
  double bearing_rad = 0.0;
};

// What one robot's drivers recorded over step `step`, the interval (stamp_s - interval_s,
// stamp_s] (stamps in s since the replay's start):
//   odometry  the time-weighted mean of the commanded (v, w) over the interval; a command
//             holds until the next one, and before a robot's first one it stands still
//             (times shifted by odometry_delay_s);
//   camera    every reading whose time (less camera_latency_s) rounds to this step (at most
//             step_s / 2 away), the first of each subject if it was read twice;
//   truth     Vicon interpolated to stamp_s, if samples bracket it within max_truth_gap_s.
struct ReplayFrame {
  int64_t step = 0;
  double stamp_s = 0.0;
  double interval_s = 0.0;        // 0 at step 0
  double velocity_m_s = 0.0;
  double turn_rate_rad_s = 0.0;
  std::vector<ReplaySighting> robots;     // other robots of the replay
  std::vector<ReplaySighting> landmarks;  // surveyed landmarks
  std::optional<Pose2> truth;
};

// What the replay left out of a robot's camera log, and why: none of it reaches an agent.
struct SightingCounts {
  int used_robot = 0;
  int used_landmark = 0;
  int unknown_barcode = 0;    // no subject in Barcodes.dat (a misread): counted by the parser
  int own_barcode = 0;        // the robot's own barcode: a misread
  int not_replayed = 0;       // a robot subject that is not part of this replay
  int out_of_range = 0;       // range outside [min_range_m, max_range_m]
  int outside_window = 0;     // before step 0 or after the last step
  int duplicate = 0;          // a second reading of one subject within one step
};

struct ReplayRobot {
  int id = 0;                 // the dataset's subject number
  Pose2 start = Pose2::Zero();  // truth at step 0
  double first_odometry_s = 0.0;  // relative to the replay's start; > 0: stands still until then
  double truth_end_s = 0.0;       // the last truth sample, relative to the replay's start
  std::vector<ReplayFrame> frames;  // one per step, 0..last_step
  SightingCounts sightings;
  int64_t truth_steps = 0;    // steps with truth (the ones the monitor can score)
};

struct ReplayTimeline {
  double start_time_s = 0.0;  // dataset time (Unix s) of step 0
  double step_s = 0.0;
  int64_t last_step = 0;
  std::vector<ReplayRobot> robots;  // the dataset's order (ascending subject)
  std::map<int, datasets::LandmarkSurvey> landmarks;  // by subject

  double duration_s() const { return static_cast<double>(last_step) * step_s; }
};

struct ReplayBuildResult {
  std::optional<ReplayTimeline> timeline;
  std::string error;  // one line when `timeline` is empty
};

// Cuts `dataset` into steps. `robot_ids` selects the replayed robots (empty: all of the
// dataset's); each needs truth at step 0 (its start pose) and odometry. Deterministic.
ReplayBuildResult BuildReplayTimeline(const datasets::MrclamDataset& dataset,
                                      const ReplayOptions& options,
                                      const std::vector<int>& robot_ids = {});

// Truth of `log` at dataset time `t_s`: linear in x, y and (wrapped) heading between the two
// samples around it, if they are at most `max_gap_s` apart.
std::optional<Pose2> InterpolateTruth(const std::vector<datasets::TruthSample>& truth, double t_s,
                                      double max_gap_s);

}  // namespace swarm::replay
