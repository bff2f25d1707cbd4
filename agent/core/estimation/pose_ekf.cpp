#include "agent/core/estimation/pose_ekf.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "agent/core/estimation/golden_section.h"
#include "common/geometry/angle.h"

namespace swarm::estimation {
namespace {

// Linearises `measurement` at `x` and forms the wrapped innovation; false when anything about
// it is unusable, so that one bad reading cannot reach the state.
bool Linearize(const Measurement& measurement, const Pose2& x, Eigen::VectorXd* innovation,
               Eigen::MatrixXd* jacobian) {
  const Eigen::Index m = measurement.z.size();
  if (m == 0 || !measurement.z.allFinite() || !measurement.model) return false;
  if (measurement.R.rows() != m || !IsValidCovariance(measurement.R)) return false;
  for (const int row : measurement.angular_rows) {
    if (row < 0 || row >= m) return false;
  }
  Linearization linearization = measurement.model(x);
  if (linearization.predicted.size() != m || linearization.jacobian.rows() != m ||
      linearization.jacobian.cols() != 3 || !linearization.predicted.allFinite() ||
      !linearization.jacobian.allFinite()) {
    return false;
  }
  *innovation = measurement.z - linearization.predicted;
  for (const int row : measurement.angular_rows) {
    (*innovation)[row] = WrapAngle((*innovation)[row]);
  }
  *jacobian = std::move(linearization.jacobian);
  return true;
}

// WrapAngle may move an in-range angle by an ulp; leaving it alone keeps a no-op exact.
double Wrapped(double angle_rad) {
  return (angle_rad >= -std::numbers::pi && angle_rad < std::numbers::pi) ? angle_rad
                                                                          : WrapAngle(angle_rad);
}

Eigen::Matrix3d Symmetrized(const Eigen::Matrix3d& P) { return 0.5 * (P + P.transpose()); }

// Exact comparison on purpose: one peer's estimate of one step arrives by two routes with the
// same bits; anything else is another estimate, whose correlation with this one is unknown.
bool SameSource(const Measurement::SharedSource& a, const Measurement::SharedSource& b) {
  return a.pose == b.pose && a.covariance == b.covariance;
}

// `shared` is a symmetric, positive semi-definite part of `total` with total - shared also
// positive semi-definite (to rounding).
bool IsSplitOf(const Eigen::MatrixXd& shared, const Eigen::MatrixXd& total) {
  if (!shared.allFinite()) return false;
  const double scale = std::max(total.cwiseAbs().maxCoeff(), 1e-300);
  const double asymmetry = (shared - shared.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > kCovarianceSymmetryTolerance * scale) {
    return false;
  }
  const double tolerance = -1e-9 * scale;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> shared_eig(shared);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> rest_eig(total - shared);
  return shared_eig.info() == Eigen::Success && rest_eig.info() == Eigen::Success &&
         shared_eig.eigenvalues().minCoeff() >= tolerance &&
         rest_eig.eigenvalues().minCoeff() >= tolerance;
}

// CI's weight stays inside (0, 1): at the ends one side's covariance is divided by zero.
constexpr double kMinOmega = 1e-4;
// The fused trace is flat at its minimum, so omega to 1e-4 changes it by about 1e-8 relative.
constexpr double kOmegaTolerance = 1e-4;


}  // namespace

PoseEkf::PoseEkf(const Pose2& x0, const Eigen::Matrix3d& P0, double wheel_scale_sigma,
                 WheelScaleStates scale_states) {
  assert(std::isfinite(wheel_scale_sigma) && wheel_scale_sigma >= 0.0);
  has_scale_states_ = wheel_scale_sigma > 0.0;
  estimate_ = has_scale_states_ && scale_states == WheelScaleStates::kEstimate;
  P_scale_ = Eigen::Matrix2d::Identity() * wheel_scale_sigma * wheel_scale_sigma;
  Reset(x0, P0);
}

void PoseEkf::Reset(const Pose2& x, const Eigen::Matrix3d& P) {
  assert(x.allFinite());
  assert(IsValidCovariance(P));
  x_ = x;
  x_[kTheta] = Wrapped(x_[kTheta]);
  P_ = Symmetrized(P);
  C_.setZero();
}

void PoseEkf::Restore(const Pose2& x, const AugmentedCovariance& P,
                      const Eigen::Vector2d& wheel_scale) {
  Reset(x, P.topLeftCorner<3, 3>());
  if (has_scale_states_) C_ = P.topRightCorner<3, 2>();
  if (estimate_) {
    b_ = wheel_scale;
    P_scale_ = P.bottomRightCorner<2, 2>();
  }
}

Eigen::MatrixXd PoseEkf::ScaleGain(const Eigen::LLT<Eigen::MatrixXd>& S,
                                   const Eigen::MatrixXd& H) const {
  if (!estimate_) return Eigen::MatrixXd::Zero(2, H.rows());
  return S.solve(H * C_).transpose();
}

void PoseEkf::ApplyGain(const Eigen::MatrixXd& K, const Eigen::LLT<Eigen::MatrixXd>& S,
                        const Eigen::MatrixXd& H, const Eigen::MatrixXd& R,
                        const Eigen::VectorXd& nu, const Eigen::Matrix3d& P_prior) {
  const Eigen::Matrix3d I_KH = Eigen::Matrix3d::Identity() - K * H;
  x_ += K * nu;
  x_[kTheta] = Wrapped(x_[kTheta]);
  if (!has_scale_states_) {
    P_ = Symmetrized(I_KH * P_prior * I_KH.transpose() + K * R * K.transpose());
    return;
  }
  const Eigen::MatrixXd K_b = ScaleGain(S, H);
  b_ += K_b * nu;
  // Over (pose, b): gain [K; K_b], H [H 0], so I - K H = [I - K H, 0; -K_b H, I].
  const Eigen::Index m = H.rows();
  Eigen::MatrixXd gain(5, m);
  gain << K, K_b;
  AugmentedCovariance prior;
  prior << P_prior, C_, C_.transpose(), P_scale_;
  AugmentedCovariance A = AugmentedCovariance::Identity();
  A.leftCols<3>() -= gain * H;
  AugmentedCovariance posterior = A * prior * A.transpose() + gain * R * gain.transpose();
  posterior = 0.5 * (posterior + posterior.transpose()).eval();
  P_ = posterior.topLeftCorner<3, 3>();
  C_ = posterior.topRightCorner<3, 2>();
  P_scale_ = posterior.bottomRightCorner<2, 2>();
}

AugmentedCovariance PoseEkf::augmented_covariance() const {
  AugmentedCovariance P = AugmentedCovariance::Zero();
  P.topLeftCorner<3, 3>() = P_;
  P.topRightCorner<3, 2>() = C_;
  P.bottomLeftCorner<2, 3>() = C_.transpose();
  P.bottomRightCorner<2, 2>() = P_scale_;
  return P;
}

void PoseEkf::Predict(const MotionPrediction& prediction) {
  x_ = prediction.mean;
  x_[kTheta] = Wrapped(x_[kTheta]);
  if (has_scale_states_) {
    // [pose; b] = [F B; 0 I] [pose; b] + noise: the augmented F P F^T, expanded by blocks.
    const Eigen::Matrix3d& F = prediction.F;
    const Eigen::Matrix<double, 3, 2>& B = prediction.B;
    const Eigen::Matrix3d FCBt = F * C_ * B.transpose();
    P_ = Symmetrized(F * P_ * F.transpose() + FCBt + FCBt.transpose() +
                     B * P_scale_ * B.transpose() + prediction.Q);
    C_ = F * C_ + B * P_scale_;
  } else {
    P_ = Symmetrized(prediction.F * P_ * prediction.F.transpose() + prediction.Q);
  }
}

void PoseEkf::Predict(const VelocityOdometry& odometry, const VelocityNoiseOptions& noise) {
  Predict(PredictVelocityMotion(x_, odometry, noise));
}

CorrectionReport PoseEkf::Correct(std::span<const Measurement> measurements,
                                  double gate_probability) {
  CorrectionReport report;

  // Accepted measurements: innovation nu_i, Jacobian H_i and covariance R_i (all of it taken
  // as independent of our estimate: R_shared is for split CI).
  struct Accepted {
    Eigen::VectorXd nu;
    Eigen::MatrixXd H;
    const Eigen::MatrixXd* R;
  };
  std::vector<Accepted> accepted;
  accepted.reserve(measurements.size());
  Eigen::Index stacked_dim = 0;

  for (const Measurement& measurement : measurements) {
    // (0) Validate and (1) linearise at the prior x: nu_i = z_i - h_i(x), angles wrapped.
    Accepted candidate{Eigen::VectorXd(), Eigen::MatrixXd(), &measurement.R};
    if (!Linearize(measurement, x_, &candidate.nu, &candidate.H)) {
      ++report.rejected_invalid;
      continue;
    }

    // (2) Mahalanobis gate on the measurement alone: d^2 = nu_i^T S_i^-1 nu_i,
    //     S_i = H_i P H_i^T + R_i, against the chi-square quantile of its dimension.
    if (measurement.gate &&
        !WithinGate(candidate.nu, candidate.H * P_ * candidate.H.transpose() + measurement.R,
                    gate_probability)) {
      ++report.gated;
      continue;
    }
    stacked_dim += candidate.nu.size();
    accepted.push_back(std::move(candidate));
  }
  if (accepted.empty()) return report;

  // (3) Stack: z, h -> nu (m), H (m x 3), R block diagonal (m x m).
  Eigen::VectorXd nu(stacked_dim);
  Eigen::MatrixXd H(stacked_dim, 3);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(stacked_dim, stacked_dim);
  Eigen::Index row = 0;
  for (const Accepted& item : accepted) {
    const Eigen::Index m = item.nu.size();
    nu.segment(row, m) = item.nu;
    H.middleRows(row, m) = item.H;
    R.block(row, row, m, m) = *item.R;
    row += m;
  }

  // (4) Innovation covariance S = H P H^T + R and gain K = P H^T S^-1. S is SPD because R is,
  //     so K^T = S^-1 (H P) is a Cholesky solve; no explicit inverse.
  const Eigen::MatrixXd PHt = P_ * H.transpose();
  const Eigen::MatrixXd S = H * PHt + R;
  const Eigen::LLT<Eigen::MatrixXd> S_llt(S);
  if (S_llt.info() != Eigen::Success) {
    // Only reachable with a P that has lost definiteness; refuse rather than corrupt x.
    report.rejected_invalid += static_cast<int>(accepted.size());
    return report;
  }
  const Eigen::MatrixXd K = S_llt.solve(PHt.transpose()).transpose();
  report.nis = nu.dot(S_llt.solve(nu));

  // (5) State update x = x + K nu, theta wrapped, and the Joseph form
  //     P = (I - K H) P (I - K H)^T + K R K^T: stays symmetric positive definite under
  //     rounding and for any gain, unlike (I - K H) P. With wheel-scale states the same over
  //     (pose, b), their gain K_b = C^T H^T S^-1 (zero for consider states, which then keep
  //     P_b and get C = (I - K H) C).
  ApplyGain(K, S_llt, H, R, nu, P_);

  report.fused = static_cast<int>(accepted.size());
  return report;
}

CorrectionReport PoseEkf::CorrectCovarianceIntersection(const Measurement& measurement,
                                                        double gate_probability) {
  return CorrectCovarianceIntersection(std::span<const Measurement>(&measurement, 1),
                                       gate_probability);
}

CorrectionReport PoseEkf::CorrectCovarianceIntersection(std::span<const Measurement> group,
                                                        double gate_probability) {
  return SplitCovarianceIntersection(group, gate_probability, CiOptions(), /*one_source=*/true);
}

CorrectionReport PoseEkf::SplitCovarianceIntersection(std::span<const Measurement> group,
                                                      double gate_probability,
                                                      const CiOptions& options,
                                                      bool one_source) {
  CorrectionReport report;
  if (!(options.correlation_bound >= 0.0 && options.correlation_bound <= 1.0)) {
    report.rejected_invalid = static_cast<int>(group.size());  // no bound to fuse them with
    return report;
  }
  const bool joint = group.size() > 1 && one_source;
  const Measurement::SharedSource* source = nullptr;
  struct Accepted {
    Eigen::VectorXd nu;
    Eigen::MatrixXd H;
    Eigen::MatrixXd R_shared;
    const Measurement* measurement;
  };
  std::vector<Accepted> accepted;
  accepted.reserve(group.size());
  Eigen::Index stacked_dim = 0;
  for (const Measurement& measurement : group) {
    // (0) Validate and (1) linearise at the prior, as in Correct(); the split must be a split:
    //     R_shared symmetric and no larger than R (R - R_shared is a sensor's covariance).
    Accepted candidate{Eigen::VectorXd(), Eigen::MatrixXd(), Eigen::MatrixXd(), &measurement};
    if (!Linearize(measurement, x_, &candidate.nu, &candidate.H)) {
      ++report.rejected_invalid;
      continue;
    }
    const Eigen::Index m = candidate.nu.size();
    const auto& shared = measurement.shared_source;
    const bool has_source = shared && shared->jacobian.rows() == m &&
                            shared->jacobian.cols() == 3 && shared->jacobian.allFinite() &&
                            shared->covariance.allFinite() && shared->pose.allFinite();
    if ((shared && !has_source) ||
        (joint && (!has_source || (source != nullptr && !SameSource(*source, *shared))))) {
      ++report.rejected_invalid;  // malformed, or no known cross-correlation with the group
      continue;
    }
    if (measurement.R_shared.size() == 0) {
      candidate.R_shared = Eigen::MatrixXd::Zero(m, m);  // all of R is the sensor's own
    } else if (measurement.R_shared.rows() == m && measurement.R_shared.cols() == m &&
               IsSplitOf(measurement.R_shared, measurement.R)) {
      candidate.R_shared = measurement.R_shared;
    } else {
      ++report.rejected_invalid;
      continue;
    }
    // (2) Gate on the plain innovation covariance: CI changes the weights, not the evidence.
    if (measurement.gate &&
        !WithinGate(candidate.nu, candidate.H * P_ * candidate.H.transpose() + measurement.R,
                    gate_probability)) {
      ++report.gated;
      continue;
    }
    if (joint && source == nullptr) source = &*shared;
    stacked_dim += m;
    accepted.push_back(std::move(candidate));
  }
  if (accepted.empty()) return report;

  // (3) Stack nu, H; the independent noise R_i block diagonal; the shared part R_s: each
  //     member's own R_shared on the diagonal, and J_a P_o J_b^T between two members that
  //     carry the same source (one peer estimate by two routes). Different sources are taken
  //     as uncorrelated with each other; only their correlation with us is unknown.
  Eigen::VectorXd nu(stacked_dim);
  Eigen::MatrixXd H(stacked_dim, 3);
  Eigen::MatrixXd R_independent = Eigen::MatrixXd::Zero(stacked_dim, stacked_dim);
  Eigen::MatrixXd R_shared = Eigen::MatrixXd::Zero(stacked_dim, stacked_dim);
  Eigen::Index row = 0;
  for (const Accepted& a : accepted) {
    const Eigen::Index m = a.nu.size();
    nu.segment(row, m) = a.nu;
    H.middleRows(row, m) = a.H;
    R_independent.block(row, row, m, m) = a.measurement->R - a.R_shared;
    R_shared.block(row, row, m, m) = a.R_shared;
    const auto& source_a = a.measurement->shared_source;
    Eigen::Index column = 0;
    for (const Accepted& b : accepted) {
      const auto& source_b = b.measurement->shared_source;
      if (&a != &b && source_a && source_b && SameSource(*source_a, *source_b)) {
        R_shared.block(row, column, m, b.nu.size()) =
            source_a->jacobian * source_a->covariance * source_b->jacobian.transpose();
      }
      column += b.nu.size();
    }
    row += m;
  }

  // (4) Split CI: our P and the shared part are weighed, the independent noise is not:
  //     P(omega) = P / omega, R(omega) = R_i + R_s / (1 - omega); omega minimises
  //     trace((omega P^-1 + H^T R(omega)^-1 H)^-1). With a correlation bound rho < 1 the
  //     factors are 1 + rho (1 - omega) / omega and 1 + rho omega / (1 - omega) (CiOptions).
  const double rho = options.correlation_bound;
  const auto prior_factor = [rho](double omega) { return 1.0 + rho * (1.0 - omega) / omega; };
  const auto shared_factor = [rho](double omega) { return 1.0 + rho * omega / (1.0 - omega); };
  const auto inflated_R = [&](double omega) -> Eigen::MatrixXd {
    return R_independent + shared_factor(omega) * R_shared;
  };
  const Eigen::LLT<Eigen::Matrix3d> P_llt(P_);
  if (P_llt.info() != Eigen::Success) {
    report.rejected_invalid += static_cast<int>(accepted.size());
    return report;
  }
  const auto inflated_P = [&](double omega) -> Eigen::Matrix3d {
    return prior_factor(omega) * P_;
  };
  const auto fused_trace = [&](double omega) {
    const Eigen::LLT<Eigen::MatrixXd> R_llt(inflated_R(omega));
    if (R_llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
    const Eigen::LLT<Eigen::Matrix3d> prior_llt(inflated_P(omega));
    if (prior_llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
    const Eigen::Matrix3d info = prior_llt.solve(Eigen::Matrix3d::Identity()) +
                                 H.transpose() * R_llt.solve(H);
    const Eigen::LLT<Eigen::Matrix3d> llt(info);
    if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
    return llt.solve(Eigen::Matrix3d::Identity()).trace();
  };
  const double omega = MinimizeUnimodal(fused_trace, kMinOmega, 1.0 - kMinOmega, kOmegaTolerance);

  // (5) The CI update is a Kalman update with the inflated prior and measurement covariances;
  //     state and Joseph form as in Correct().
  const Eigen::Matrix3d P_ci = inflated_P(omega);
  const Eigen::MatrixXd R_ci = inflated_R(omega);
  const Eigen::MatrixXd PHt = P_ci * H.transpose();
  const Eigen::LLT<Eigen::MatrixXd> S_ci(H * PHt + R_ci);
  if (S_ci.info() != Eigen::Success) {
    report.rejected_invalid += static_cast<int>(accepted.size());
    return report;
  }
  const Eigen::MatrixXd K = S_ci.solve(PHt.transpose()).transpose();
  const Eigen::LDLT<Eigen::MatrixXd> S_plain(H * P_ * H.transpose() + R_independent + R_shared);
  report.nis = nu.dot(S_plain.solve(nu));
  // Only the pose block was inflated: the augmented bound [P_ci C; C^T P_b] holds when the
  // peer's error is uncorrelated with our wheels' scale errors (see the class comment).
  ApplyGain(K, S_ci, H, R_ci, nu, P_ci);
  report.fused = static_cast<int>(accepted.size());
  return report;
}

CorrectionReport PoseEkf::CorrectPeersCovarianceIntersection(
    std::span<const Measurement> measurements, double gate_probability,
    const CiOptions& options) {
  if (options.one_weight_per_step) {
    return SplitCovarianceIntersection(measurements, gate_probability, options,
                                       /*one_source=*/false);
  }
  // Otherwise: group by source in arrival order; a measurement without one is a group of its
  // own.
  struct Group {
    std::vector<Measurement> members;
    double shared_per_row = 0.0;  // mean shared variance per measurement row: the sort key
  };
  std::vector<Group> groups;
  for (const Measurement& measurement : measurements) {
    Group* into = nullptr;
    if (options.joint_per_source && measurement.shared_source) {
      for (Group& group : groups) {
        const auto& first = group.members.front().shared_source;
        if (first && SameSource(*first, *measurement.shared_source)) {
          into = &group;
          break;
        }
      }
    }
    if (into == nullptr) into = &groups.emplace_back();
    into->members.push_back(measurement);
  }
  for (Group& group : groups) {
    double trace = 0.0;
    Eigen::Index rows = 0;
    for (const Measurement& member : group.members) {
      const Eigen::MatrixXd& shared = member.R_shared.size() > 0 ? member.R_shared : member.R;
      trace += shared.allFinite() ? shared.trace() : 0.0;
      rows += shared.rows();
    }
    group.shared_per_row = rows > 0 ? trace / static_cast<double>(rows) : 0.0;
  }
  // Every CI update discounts what P already holds, so the least shared evidence goes last.
  std::stable_sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) {
    return a.shared_per_row > b.shared_per_row;
  });
  CorrectionReport total;
  for (const Group& group : groups) {
    const CorrectionReport report = SplitCovarianceIntersection(group.members, gate_probability,
                                                                options, /*one_source=*/true);
    total.fused += report.fused;
    total.gated += report.gated;
    total.rejected_invalid += report.rejected_invalid;
    total.nis += report.nis;
  }
  return total;
}

}  // namespace swarm::estimation
