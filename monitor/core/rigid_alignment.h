#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace swarm::monitor {

// A planar rigid motion p -> R(rotation_rad) p + translation_m (no scale).
struct Rigid2 {
  double rotation_rad = 0.0;
  Eigen::Vector2d translation_m = Eigen::Vector2d::Zero();

  Eigen::Vector2d Apply(const Eigen::Vector2d& p) const;
};

// The rigid motion that best maps `estimated` onto `truth` (paired by index) in least squares,
// sum |R e_i + t - g_i|^2 (Kabsch / Umeyama without scale; in 2-D the rotation has a closed
// form). It removes what relative measurements cannot observe, the swarm's common frame, so
// what remains is each robot's error within the swarm. Needs at least 2 pairs of finite
// points, equal counts, and estimated points that are not all at one place; nullopt otherwise.
std::optional<Rigid2> AlignRigid2D(const std::vector<Eigen::Vector2d>& estimated,
                                   const std::vector<Eigen::Vector2d>& truth);

}  // namespace swarm::monitor
