#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/geometry/diff_drive.h"

namespace swarm::monitor {

// What the monitor observes of a trial, in the project's own types: world frame (x right, y
// up, metres, origin at the arena centre), SI units, `step` the simulation step index and
// `stamp_s` its sim time. The monitor's DDS adapter (monitor/sample_adapters.h) fills them from
// the topics; the scoring and the recording see only these.

// A robot's true pose at a step.
struct TruthSample {
  int robot_id = 0;
  int64_t step = 0;
  double stamp_s = 0.0;
  Pose2 pose = Pose2::Zero();
};

// An agent's pose estimate at a step, with its covariance over (x, y, theta) and its
// cumulative measurement counters.
struct EstimateSample {
  int robot_id = 0;
  int64_t step = 0;
  double stamp_s = 0.0;
  Pose2 pose = Pose2::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  int64_t fused_total = 0;
  int64_t gated_total = 0;
  int64_t rejected_total = 0;
};

// An agent's occupancy map: `confidence` row-major from cell (0, 0), row = y index, whose
// lower-left corner is at `origin_m`; width_cells * height_cells values when well formed.
struct MapSample {
  int robot_id = 0;
  int64_t step = 0;
  int width_cells = 0;
  int height_cells = 0;
  double resolution_m = 0.0;
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();
  int occupied_threshold = 0;
  std::vector<uint8_t> confidence;
};

// The paper's proxy position fix carried by a sensor frame: world position, sigma per axis.
struct PeerFixSample {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double sigma_m = 0.0;
};

// The parts of a robot's sensor frame the recording draws. The LiDAR is in the robot frame:
// beam i at angle_min_rad + i * angle_increment_rad (0 = forward, CCW), +inf = no return.
struct SensorSample {
  int robot_id = 0;
  int64_t step = 0;
  double stamp_s = 0.0;
  double lidar_angle_min_rad = 0.0;
  double lidar_angle_increment_rad = 0.0;
  std::vector<float> lidar_ranges_m;
  std::optional<PeerFixSample> peer_fix;
};

// One robot's range-bearing detection of a peer, bearing in the detector's frame.
struct DetectionSample {
  int detector_id = 0;
  int target_id = 0;
  int64_t step = 0;
  double stamp_s = 0.0;
  double range_m = 0.0;
  double bearing_rad = 0.0;
};

}  // namespace swarm::monitor
