#pragma once

#include <Eigen/Core>
#include <random>

#include "agent/core/estimation/motion_model.h"
#include "common/geometry/diff_drive.h"

namespace swarm::estimation::testing {

// The truth the wheel-scale tests drive: ground travel = encoder travel * (1 + b) *
// (1 + slip_sigma * n), n ~ N(0, 1) drawn from `normal` for the left wheel, then the right.
inline Pose2 DriveOnScaledTerrain(const Pose2& truth, const WheelOdometry& u,
                                  const Eigen::Vector2d& b, double slip_sigma,
                                  const DiffDriveGeometry& geometry,
                                  std::normal_distribution<double>& normal, std::mt19937_64& rng) {
  const double left_m =
      geometry.wheel_radius_m * u.left_rad * (1 + b[0]) * (1 + slip_sigma * normal(rng));
  const double right_m =
      geometry.wheel_radius_m * u.right_rad * (1 + b[1]) * (1 + slip_sigma * normal(rng));
  return IntegrateDiffDrive(truth, left_m, right_m, geometry.wheel_base_m);
}

}  // namespace swarm::estimation::testing
