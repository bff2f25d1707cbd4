#include "agent/core/estimation/covariance_intersection.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "agent/core/estimation/golden_section.h"

namespace swarm::estimation {
namespace {

struct Information {
  Eigen::MatrixXd matrix;  // Y = P^-1
  Eigen::VectorXd vector;  // y = P^-1 x
};

std::optional<Information> ToInformation(const Eigen::VectorXd& mean,
                                         const Eigen::MatrixXd& covariance) {
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  if (llt.info() != Eigen::Success) return std::nullopt;
  const Eigen::Index n = covariance.rows();
  return Information{llt.solve(Eigen::MatrixXd::Identity(n, n)), llt.solve(mean)};
}

}  // namespace

std::optional<CovarianceIntersection> FuseCovarianceIntersection(const Eigen::VectorXd& a,
                                                                 const Eigen::MatrixXd& A,
                                                                 const Eigen::VectorXd& b,
                                                                 const Eigen::MatrixXd& B) {
  const Eigen::Index n = a.size();
  if (n == 0 || b.size() != n || A.rows() != n || A.cols() != n || B.rows() != n || B.cols() != n ||
      !a.allFinite() || !b.allFinite() || !A.allFinite() || !B.allFinite()) {
    return std::nullopt;
  }
  const std::optional<Information> info_a = ToInformation(a, A);
  const std::optional<Information> info_b = ToInformation(b, B);
  if (!info_a || !info_b) return std::nullopt;

  // w Y_a + (1 - w) Y_b is SPD for every w in [0, 1], so the LLT cannot fail here.
  const auto fuse = [&](double omega) {
    const Eigen::MatrixXd Y = omega * info_a->matrix + (1.0 - omega) * info_b->matrix;
    const Eigen::LLT<Eigen::MatrixXd> llt(Y);
    CovarianceIntersection result;
    result.omega = omega;
    result.covariance = llt.solve(Eigen::MatrixXd::Identity(n, n));
    result.covariance = 0.5 * (result.covariance + result.covariance.transpose());
    result.mean = llt.solve(omega * info_a->vector + (1.0 - omega) * info_b->vector);
    return result;
  };
  const auto cost = [&](double omega) { return fuse(omega).covariance.trace(); };

  // trace(C(w)) is convex in w, so golden-section search finds the minimum.
  double best = MinimizeUnimodal(cost, 0.0, 1.0, 1e-12);
  // The search never evaluates the ends, where the optimum lies when one estimate dominates.
  double best_cost = cost(best);
  for (const double end : {0.0, 1.0}) {
    const double end_cost = cost(end);
    if (end_cost < best_cost) {
      best = end;
      best_cost = end_cost;
    }
  }
  return fuse(best);
}

}  // namespace swarm::estimation
