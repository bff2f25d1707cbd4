#pragma once

#include "common/geometry/diff_drive.h"
#include "scenario.pb.h"

namespace swarm::config {

// A scenario's pose (start poses, beacons) as the estimators' and the world's Pose2.
inline Pose2 ToPose2(const Pose& pose) { return Pose2(pose.x_m(), pose.y_m(), pose.theta_rad()); }

}  // namespace swarm::config
