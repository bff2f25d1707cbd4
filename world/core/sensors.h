#pragma once

#include <Eigen/Core>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include "common/geometry/diff_drive.h"
#include "world/core/arena.h"
#include "world/core/ray_cast.h"

namespace swarm::world {

// Planar LiDAR (Hokuyo URG-04LX as in the paper), mounted at the robot centre.
//
// Robot frame: x forward, y left, angles CCW from forward. Beam i (0 <= i < beams) points at
//   angle_i = -fov_rad / 2 + i * fov_rad / (beams - 1)
// so index 0 is the RIGHT-most beam and index beams-1 the LEFT-most (667 beams: 0.36 deg apart):
//
//                         forward: +x, 0 deg, i = (beams-1)/2
//                                    ^
//                 left part          |          right part
//              (+40 .. +120 deg)     |      (-120 .. -40 deg)
//                          \    middle part    /
//                           \  (-40 .. +40)   /
//         +y  <--------------(    robot    )
//                           /                 \   (parts: the autopilot's thirds)
//        +120 deg, i = beams-1                -120 deg, i = 0
//                       (120 deg blind arc behind)
//
// Ranges are metres, float. A beam with no return within max_range_m reads +infinity; a return
// closer than min_range_m reads 0 (too close to measure). Otherwise the true range plus
// N(0, range_sigma_m), kept within [min_range_m, max_range_m].
struct LidarOptions {
  double fov_rad = 240.0 * std::numbers::pi / 180.0;  // (0, 2 pi]
  int beams = 667;                                    // >= 2
  double max_range_m = 5.6;                           // > min_range_m
  double min_range_m = 0.02;                          // >= 0
  double range_sigma_m = 0.02;                        // >= 0
};

// Beam angle [rad] in the robot frame for beam `index`, see LidarOptions.
double LidarBeamAngle(const LidarOptions& options, int index);

// One scan from `pose` (world frame) against `segments` and `discs` (the other robots; never the
// scanning robot itself). Draws one noise sample per beam with a return from `rng`.
std::vector<float> SimulateLidar(const std::vector<Segment>& segments, std::span<const Disc> discs,
                                 const Pose2& pose, const LidarOptions& options,
                                 std::mt19937_64& rng);

// Wheel slip. The encoders report the true wheel ROTATION exactly; what the ground does with it
// is the error source, as on a real robot. Per wheel and step:
//   ground travel [m] = wheel_radius * rotation * scale * N(1, random_sigma)
struct WheelSlipOptions {
  double random_sigma = 0.02;  // >= 0; the paper's per-step multiplicative slip
  double left_scale = 1.0;     // > 0; systematic ground-travel scale (harsh terrain, sand)
  double right_scale = 1.0;    // > 0
};

struct WheelTravel {
  double left_m;
  double right_m;
};

// One step's ground travel per unit of wheel rotation and radius: the terrain's scale times
// that step's random slip, drawn left then right. Travel() gives each wheel's ground travel
// [m, signed] for wheel rotations [rad, signed] in that step.
struct WheelSlip {
  double left = 1.0;
  double right = 1.0;
  WheelTravel Travel(double left_rotation_rad, double right_rotation_rad,
                     double wheel_radius_m) const {
    return {wheel_radius_m * left_rotation_rad * left, wheel_radius_m * right_rotation_rad * right};
  }
};
WheelSlip DrawWheelSlip(const WheelSlipOptions& options, std::mt19937_64& rng);


// Yaw-only IMU: reports WrapAngle(true theta + N(0, yaw_sigma_rad)), world frame, rad.
struct ImuOptions {
  double yaw_sigma_rad = 0.02;  // >= 0
};

double SimulateImuYaw(double true_theta_rad, const ImuOptions& options, std::mt19937_64& rng);

// The paper's "peer fix" proxy: every period_s, true x, y plus N(0, sigma_m) per axis (world
// frame, metres). Kept so the paper's setting can be reproduced next to real peer measurements.
struct PeerFixOptions {
  double period_s = 4.0;  // > 0
  double sigma_m = 0.02;  // >= 0
  bool enabled = true;
};

Eigen::Vector2d SimulatePeerFix(const Pose2& true_pose, const PeerFixOptions& options,
                                std::mt19937_64& rng);

// The peer sensor: range and bearing from a robot to each other robot it can see. Bearing is
// in the detector's frame (0 = forward, CCW positive, [-pi, pi)); range between centres [m].
// A peer is seen when it is within range_m, inside the field of view, not hidden behind a
// wall (line of sight between centres) and the detection draw succeeds.
struct PeerSensorOptions {
  bool enabled = false;
  double range_m = 4.0;                       // > 0
  double fov_rad = 2.0 * std::numbers::pi;    // (0, 2 pi], centred on the robot's heading
  double range_sigma_m = 0.02;                // >= 0
  double bearing_sigma_rad = 0.01;            // >= 0
  double detection_probability = 1.0;         // [0, 1]
};

struct PeerSighting {
  int target_id;
  double range_m;
  double bearing_rad;
};

}  // namespace swarm::world
