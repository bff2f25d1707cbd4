#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "agent/core/estimation/pose_ekf.h"
#include "common/geometry/angle.h"

namespace swarm::estimation::testing {

// Standard normal vectors from one seeded stream, for the consistency experiments.
class NormalDraws {
 public:
  explicit NormalDraws(uint64_t seed) : rng_(seed) {}
  Eigen::VectorXd operator()(int n) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = normal_(rng_);
    return v;
  }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// The filter's pose NEES against the truth (3 dof, heading error wrapped).
inline double PoseNees(const PoseEkf& ekf, const Pose2& truth) {
  Eigen::Vector3d e = ekf.state() - truth;
  e[kTheta] = WrapAngle(e[kTheta]);
  return e.dot(ekf.covariance().llt().solve(e));
}

}  // namespace swarm::estimation::testing
