#include "world/core/sensors.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/geometry/angle.h"

namespace swarm::world {

double LidarBeamAngle(const LidarOptions& options, int index) {
  return -0.5 * options.fov_rad + index * options.fov_rad / (options.beams - 1);
}

std::vector<float> SimulateLidar(const std::vector<Segment>& segments, std::span<const Disc> discs,
                                 const Pose2& pose, const LidarOptions& options,
                                 std::mt19937_64& rng) {
  const int beams = std::max(options.beams, 0);
  std::vector<float> ranges(static_cast<size_t>(beams));
  const Eigen::Vector2d origin(pose[kX], pose[kY]);
  // One sin/cos per scan; beam directions follow by rotating by the beam spacing.
  const double first_angle = pose[kTheta] + LidarBeamAngle(options, 0);
  const double spacing = beams > 1 ? options.fov_rad / (beams - 1) : 0.0;
  const Eigen::Vector2d first(std::cos(first_angle), std::sin(first_angle));
  const double cos_step = std::cos(spacing);
  const double sin_step = std::sin(spacing);
  Eigen::Vector2d direction = first;
  // A zero sigma is a valid option but not a valid distribution parameter; it is never drawn.
  std::normal_distribution<double> noise(0.0,
                                         options.range_sigma_m > 0.0 ? options.range_sigma_m : 1.0);
  for (int i = 0; i < beams; ++i) {
    // Re-seed the rotation from exact trigonometry every 64 beams so rounding cannot build up.
    if (i % 64 == 0) {
      const double angle = pose[kTheta] + LidarBeamAngle(options, i);
      direction = Eigen::Vector2d(std::cos(angle), std::sin(angle));
    }
    const double distance = CastRayAlong(segments, discs, origin, direction, options.max_range_m);
    float reading = std::numeric_limits<float>::infinity();
    if (std::isfinite(distance)) {
      if (distance < options.min_range_m) {
        reading = 0.0f;
      } else {
        const double noisy = options.range_sigma_m > 0.0 ? distance + noise(rng) : distance;
        reading = static_cast<float>(std::clamp(noisy, options.min_range_m, options.max_range_m));
      }
    }
    ranges[static_cast<size_t>(i)] = reading;
    direction = Eigen::Vector2d(cos_step * direction.x() - sin_step * direction.y(),
                                sin_step * direction.x() + cos_step * direction.y());
  }
  return ranges;
}

WheelSlip DrawWheelSlip(const WheelSlipOptions& options, std::mt19937_64& rng) {
  double left_factor = 1.0;
  double right_factor = 1.0;
  if (options.random_sigma > 0.0) {
    std::normal_distribution<double> slip(1.0, options.random_sigma);
    left_factor = slip(rng);
    right_factor = slip(rng);
  }
  return {options.left_scale * left_factor, options.right_scale * right_factor};
}

double SimulateImuYaw(double true_theta_rad, const ImuOptions& options, std::mt19937_64& rng) {
  if (options.yaw_sigma_rad <= 0.0) return WrapAngle(true_theta_rad);
  std::normal_distribution<double> noise(0.0, options.yaw_sigma_rad);
  return WrapAngle(true_theta_rad + noise(rng));
}

Eigen::Vector2d SimulatePeerFix(const Pose2& true_pose, const PeerFixOptions& options,
                                std::mt19937_64& rng) {
  if (options.sigma_m <= 0.0) return Eigen::Vector2d(true_pose[kX], true_pose[kY]);
  std::normal_distribution<double> noise(0.0, options.sigma_m);
  const double dx = noise(rng);
  const double dy = noise(rng);
  return Eigen::Vector2d(true_pose[kX] + dx, true_pose[kY] + dy);
}

}  // namespace swarm::world
