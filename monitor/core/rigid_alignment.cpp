#include "monitor/core/rigid_alignment.h"

#include <cmath>

namespace swarm::monitor {

Eigen::Vector2d Rigid2::Apply(const Eigen::Vector2d& p) const {
  const double c = std::cos(rotation_rad), s = std::sin(rotation_rad);
  return Eigen::Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y()) + translation_m;
}

std::optional<Rigid2> AlignRigid2D(const std::vector<Eigen::Vector2d>& estimated,
                                   const std::vector<Eigen::Vector2d>& truth) {
  const size_t n = estimated.size();
  if (n < 2 || truth.size() != n) return std::nullopt;
  Eigen::Vector2d mean_e = Eigen::Vector2d::Zero(), mean_g = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < n; ++i) {
    if (!estimated[i].allFinite() || !truth[i].allFinite()) return std::nullopt;
    mean_e += estimated[i];
    mean_g += truth[i];
  }
  mean_e /= static_cast<double>(n);
  mean_g /= static_cast<double>(n);
  // With centred points a_i, b_i the best rotation maximises sum b_i . R a_i, i.e.
  // cos(phi) sum (a . b) + sin(phi) sum (a x b): phi = atan2(sum a x b, sum a . b). This is
  // the 2-D case of the SVD solution, with no reflection to guard against.
  double dot = 0.0, cross = 0.0, spread = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = estimated[i] - mean_e;
    const Eigen::Vector2d b = truth[i] - mean_g;
    dot += a.dot(b);
    cross += a.x() * b.y() - a.y() * b.x();
    spread += a.squaredNorm();
  }
  if (spread < 1e-18) return std::nullopt;  // one point: the rotation is undefined
  Rigid2 result;
  result.rotation_rad = std::atan2(cross, dot);
  result.translation_m = mean_g - Rigid2{result.rotation_rad, Eigen::Vector2d::Zero()}.Apply(mean_e);
  return result;
}

}  // namespace swarm::monitor
