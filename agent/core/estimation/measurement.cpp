#include "agent/core/estimation/measurement.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>
#include <limits>
#include <utility>

namespace swarm::estimation {
namespace {

// Regularised lower incomplete gamma P(s, x) from its power series,
//   P(s, x) = x^s e^-x / Gamma(s + 1) * sum_n x^n / ((s + 1) ... (s + n)),
// which converges for every x; the terms shrink once n exceeds x, and gating only needs
// moderate x, so no continued fraction is needed.
double LowerRegularizedGamma(double s, double x) {
  if (x <= 0.0) return 0.0;
  double term = 1.0;
  double sum = 1.0;
  for (int n = 1; n < 100000; ++n) {
    term *= x / (s + n);
    sum += term;
    if (term < sum * 1e-17) break;
  }
  const double log_prefactor = s * std::log(x) - x - std::lgamma(s + 1.0);
  return std::min(1.0, std::exp(log_prefactor) * sum);
}

}  // namespace

bool SameSharedSource(const Measurement::SharedSource& a, const Measurement::SharedSource& b) {
  return a.pose == b.pose && a.covariance == b.covariance;
}

Measurement MakeHeadingMeasurement(double yaw_rad, double sigma_rad) {
  Measurement measurement;
  measurement.source = "imu";
  measurement.z = Eigen::VectorXd::Constant(1, yaw_rad);
  measurement.R = Eigen::MatrixXd::Constant(1, 1, sigma_rad * sigma_rad);
  measurement.angular_rows = {0};
  measurement.model = [](const Pose2& x) {
    Linearization linearization;
    linearization.predicted = Eigen::VectorXd::Constant(1, x[kTheta]);
    linearization.jacobian = Eigen::MatrixXd::Zero(1, 3);
    linearization.jacobian(0, kTheta) = 1.0;
    return linearization;
  };
  return measurement;
}

Measurement MakePositionFix(const Eigen::Vector2d& xy_m, const Eigen::Matrix2d& covariance,
                            std::string source) {
  Measurement measurement;
  measurement.source = std::move(source);
  measurement.z = xy_m;
  measurement.R = covariance;
  measurement.model = [](const Pose2& x) {
    Linearization linearization;
    linearization.predicted = x.head<2>();
    linearization.jacobian = Eigen::MatrixXd::Zero(2, 3);
    linearization.jacobian.leftCols<2>().setIdentity();
    return linearization;
  };
  return measurement;
}

Measurement MakePoseFix(const Pose2& pose, const Eigen::Matrix3d& covariance, std::string source) {
  Measurement measurement;
  measurement.source = std::move(source);
  measurement.z = pose;
  measurement.R = covariance;
  measurement.angular_rows = {kTheta};
  measurement.model = [](const Pose2& x) {
    return Linearization{x, Eigen::MatrixXd::Identity(3, 3)};
  };
  return measurement;
}

namespace {

double ComputeChiSquareQuantile(int dof, double probability) {
  if (!(probability > 0.0)) return 0.0;
  if (probability >= 1.0) return std::numeric_limits<double>::infinity();
  const double s = 0.5 * dof;
  // The CDF is monotone, so bisection on x/2 cannot fail; grow the bracket until it holds p.
  double low = 0.0;
  double high = std::max(1.0, s);
  for (int doubling = 0; doubling < 64 && LowerRegularizedGamma(s, high) < probability;
       ++doubling) {
    low = high;
    high *= 2.0;
  }
  for (int i = 0; i < 100 && high - low > 1e-12 * high; ++i) {
    const double mid = 0.5 * (low + high);
    (LowerRegularizedGamma(s, mid) < probability ? low : high) = mid;
  }
  return low + high;  // the bisection ran on x / 2
}

}  // namespace

double ChiSquareQuantile(int dof, double probability) {
  assert(dof >= 1);
  // The gate asks the same few (dof, p) pairs every step; the bisection costs microseconds.
  struct Entry {
    int dof;
    double probability;
    double quantile;
  };
  thread_local std::vector<Entry> cache;
  for (const Entry& entry : cache) {
    if (entry.dof == dof && entry.probability == probability) return entry.quantile;
  }
  const double quantile = ComputeChiSquareQuantile(dof, probability);
  if (cache.size() < 32) cache.push_back({dof, probability, quantile});
  return quantile;
}

bool IsValidCovariance(const Eigen::MatrixXd& covariance) {
  if (covariance.rows() == 0 || covariance.rows() != covariance.cols()) return false;
  if (!covariance.allFinite()) return false;
  const double scale = covariance.cwiseAbs().maxCoeff();
  const double asymmetry = (covariance - covariance.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > kCovarianceSymmetryTolerance * scale) {
    return false;
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  return llt.info() == Eigen::Success;
}

bool WithinGate(const Eigen::VectorXd& nu, const Eigen::MatrixXd& S, double probability) {
  const Eigen::LDLT<Eigen::MatrixXd> S_ldlt(S);
  const double d2 = nu.dot(S_ldlt.solve(nu));
  return S_ldlt.info() == Eigen::Success && std::isfinite(d2) &&
         d2 <= ChiSquareQuantile(static_cast<int>(nu.size()), probability);
}

}  // namespace swarm::estimation
