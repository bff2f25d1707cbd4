#pragma once

#include <Eigen/Core>

#include "agent/core/estimation/motion_model.h"
#include "common/geometry/diff_drive.h"

namespace swarm::agent {

// Wheel rates [rad/s] measured between the last two accepted frames.
struct WheelRates {
  double left_rad_s = 0.0;
  double right_rad_s = 0.0;
};

struct DeadReckoningOptions {
  double step_s = 0.032;  // integration step [s], > 0 (the scenario's step)
  DiffDriveGeometry geometry;
  estimation::MotionNoiseOptions motion_noise;  // the filter's own, for the assumed travel
  // White error [rad/s, 1 sigma] of each wheel's assumed rate per step: nobody measures the
  // wheels during a stall, so even a robot believed still grows uncertain. >= 0.
  double rate_sigma_rad_s = 0.5;
};

struct ReckonedPose {
  Pose2 pose;
  Eigen::Matrix3d covariance;
};

// The pose `span_s` (>= 0) after (`pose`, `covariance`) if the wheels kept `rates`: the motion
// model in `step_s` steps (the last one shorter), with the filter's Q and the rate error added
// through the wheel Jacobian G. Does not touch the filter: the next frame's cumulative encoders
// replace this guess with what the wheels really did.
ReckonedPose DeadReckon(const Pose2& pose, const Eigen::Matrix3d& covariance,
                        const WheelRates& rates, double span_s,
                        const DeadReckoningOptions& options);

}  // namespace swarm::agent
