#include "agent/dead_reckoning.h"

#include <algorithm>
#include <cmath>

#include "agent/core/estimation/stacked_update.h"
#include "common/geometry/angle.h"

namespace swarm::agent {

ReckonedPose DeadReckon(const Pose2& pose, const Eigen::Matrix3d& covariance,
                        const WheelRates& rates, double span_s,
                        const DeadReckoningOptions& options) {
  ReckonedPose result{pose, covariance};
  const double radius_m = options.geometry.wheel_radius_m;
  const double rate_variance = options.rate_sigma_rad_s * options.rate_sigma_rad_s;
  for (double done_s = 0.0; done_s < span_s;) {
    // The last step is shorter so the pose lands exactly `span_s` ahead, whatever the tick.
    const double dt = std::min(options.step_s, span_s - done_s);
    const estimation::WheelOdometry increment{rates.left_rad_s * dt, rates.right_rad_s * dt};
    const estimation::MotionPrediction step = estimation::PredictMotion(
        result.pose, increment, options.geometry, options.motion_noise);
    // Travel error of each wheel from its rate error over dt: (r sigma dt)^2.
    const double travel_variance = radius_m * radius_m * rate_variance * dt * dt;
    const Eigen::Matrix3d rate_Q = travel_variance * step.G * step.G.transpose();
    result.pose = step.mean;
    result.covariance = step.F * result.covariance * step.F.transpose() + step.Q + rate_Q;
    result.covariance = estimation::Symmetrized(result.covariance);
    done_s += dt;
  }
  result.pose[kTheta] = WrapAngle(result.pose[kTheta]);
  return result;
}

}  // namespace swarm::agent
