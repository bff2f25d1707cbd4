#include "agent/core/estimation/pose_ekf.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "agent/core/estimation/golden_section.h"

namespace swarm::estimation {
namespace {

// (0) Validates `measurement` and (1) linearises it at `x`: nu = z - h(x), angular rows
// wrapped. nullopt when anything about it is unusable, so that one bad reading cannot reach
// the state. All of R is taken as independent of the estimate (R_shared is for split CI).
std::optional<LinearizedRows> Linearize(const Measurement& measurement, const Pose2& x) {
  const Eigen::Index m = measurement.z.size();
  if (m == 0 || !measurement.z.allFinite() || !measurement.model) return std::nullopt;
  if (measurement.R.rows() != m || !IsValidCovariance(measurement.R)) return std::nullopt;
  for (const int row : measurement.angular_rows) {
    if (row < 0 || row >= m) return std::nullopt;
  }
  Linearization linearization = measurement.model(x);
  if (linearization.predicted.size() != m || linearization.jacobian.rows() != m ||
      linearization.jacobian.cols() != 3 || !linearization.predicted.allFinite() ||
      !linearization.jacobian.allFinite()) {
    return std::nullopt;
  }
  LinearizedRows rows;
  rows.nu = measurement.z - linearization.predicted;
  for (const int row : measurement.angular_rows) rows.nu[row] = WrapAngle(rows.nu[row]);
  rows.H = std::move(linearization.jacobian);
  rows.R = &measurement.R;
  rows.gate = measurement.gate;
  return rows;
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

// Split CI's validation on top of Linearize: the shared source, if any, must be well formed
// (J m x 3, all finite), and R_shared a split of R. Sets the rows' shared part (zero when the
// measurement has none) and source; false when the measurement must be refused.
bool AttachSharedPart(const Measurement& measurement, LinearizedRows* rows) {
  const Eigen::Index m = rows->nu.size();
  if (const auto& shared = measurement.shared_source) {
    if (shared->jacobian.rows() != m || shared->jacobian.cols() != 3 ||
        !shared->jacobian.allFinite() || !shared->covariance.allFinite() ||
        !shared->pose.allFinite()) {
      return false;
    }
    rows->source = &*shared;
  }
  if (measurement.R_shared.size() == 0) {
    rows->R_shared = Eigen::MatrixXd::Zero(m, m);  // all of R is the sensor's own
    return true;
  }
  if (measurement.R_shared.rows() != m || measurement.R_shared.cols() != m ||
      !IsSplitOf(measurement.R_shared, measurement.R)) {
    return false;
  }
  rows->R_shared = measurement.R_shared;
  return true;
}

// CI's weight stays inside (0, 1): at the ends one side's covariance is divided by zero.
constexpr double kMinOmega = 1e-4;
// The fused trace is flat at its minimum, so omega to 1e-4 changes it by about 1e-8 relative.
constexpr double kOmegaTolerance = 1e-4;

// Split CI's inflation for weight omega in (0, 1) and correlation bound rho in [0, 1] (see
// CiOptions): our prior P becomes P (1 + rho (1 - omega) / omega), the shared part R_s of the
// noise R_s (1 + rho omega / (1 - omega)), the independent part R_i stays. rho = 1 is split CI
// itself, P / omega and R_s / (1 - omega).
struct SplitCiInflation {
  const Eigen::Matrix3d& P;
  const StackedUpdate& update;
  double rho;

  Eigen::Matrix3d Prior(double omega) const {
    const double factor = 1.0 + rho * (1.0 - omega) / omega;
    return factor * P;
  }
  Eigen::MatrixXd Noise(double omega) const {
    const double factor = 1.0 + rho * omega / (1.0 - omega);
    return update.R + factor * update.R_shared;
  }
  // trace((P(omega)^-1 + H^T R(omega)^-1 H)^-1), the fused covariance's; +inf where a factor
  // is not positive definite.
  double FusedTrace(double omega) const {
    const Eigen::LLT<Eigen::MatrixXd> R_llt(Noise(omega));
    if (R_llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
    const Eigen::LLT<Eigen::Matrix3d> prior_llt(Prior(omega));
    if (prior_llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
    const Eigen::Matrix3d info = prior_llt.solve(Eigen::Matrix3d::Identity()) +
                                 update.H.transpose() * R_llt.solve(update.H);
    const Eigen::LLT<Eigen::Matrix3d> llt(info);
    if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
    return llt.solve(Eigen::Matrix3d::Identity()).trace();
  }
  // The omega in [kMinOmega, 1 - kMinOmega] of the smallest fused trace (a unimodal function).
  double BestOmega() const {
    return MinimizeUnimodal([this](double omega) { return FusedTrace(omega); }, kMinOmega,
                            1.0 - kMinOmega, kOmegaTolerance);
  }
};

// The plain NIS nu^T (H P H^T + R_i + R_s)^-1 nu: CI changes the weights, not the evidence.
double PlainNis(const Eigen::Matrix3d& P, const StackedUpdate& update) {
  const Eigen::LDLT<Eigen::MatrixXd> S(update.H * P * update.H.transpose() + update.R +
                                       update.R_shared);
  return update.nu.dot(S.solve(update.nu));
}

// A step's peer measurements in split-CI groups: by shared source when `by_source` (in order
// of arrival; a measurement without a source is a group of its own), else one each, the group
// with the largest mean shared variance per row first. Every CI update discounts what P
// already holds, so the least shared evidence goes last.
std::vector<std::vector<Measurement>> SplitCiGroups(std::span<const Measurement> measurements,
                                                    bool by_source) {
  std::vector<std::vector<Measurement>> groups;
  for (const Measurement& measurement : measurements) {
    std::vector<Measurement>* into = nullptr;
    if (by_source && measurement.shared_source) {
      for (std::vector<Measurement>& group : groups) {
        const auto& first = group.front().shared_source;
        if (first && SameSharedSource(*first, *measurement.shared_source)) {
          into = &group;
          break;
        }
      }
    }
    if (into == nullptr) into = &groups.emplace_back();
    into->push_back(measurement);
  }
  const auto shared_per_row = [](const std::vector<Measurement>& group) {
    double trace = 0.0;
    Eigen::Index rows = 0;
    for (const Measurement& member : group) {
      const Eigen::MatrixXd& shared = member.R_shared.size() > 0 ? member.R_shared : member.R;
      trace += shared.allFinite() ? shared.trace() : 0.0;
      rows += shared.rows();
    }
    return rows > 0 ? trace / static_cast<double>(rows) : 0.0;
  };
  std::vector<std::pair<double, std::vector<Measurement>>> keyed;
  keyed.reserve(groups.size());
  for (std::vector<Measurement>& group : groups) {
    const double key = shared_per_row(group);
    keyed.emplace_back(key, std::move(group));
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  groups.clear();
  for (auto& [key, group] : keyed) groups.push_back(std::move(group));
  return groups;
}

}  // namespace

PoseEkf::PoseEkf(const Pose2& x0, const Eigen::Matrix3d& P0, double wheel_scale_sigma,
                 WheelScaleStates scale_states) {
  assert(std::isfinite(wheel_scale_sigma) && wheel_scale_sigma >= 0.0);
  scale_states_ = wheel_scale_sigma > 0.0 ? scale_states : WheelScaleStates::kNone;
  P_scale_ = Eigen::Matrix2d::Identity() * wheel_scale_sigma * wheel_scale_sigma;
  Reset(x0, P0);
}

void PoseEkf::Reset(const Pose2& x, const Eigen::Matrix3d& P) {
  assert(x.allFinite());
  assert(IsValidCovariance(P));
  x_ = x;
  x_[kTheta] = WrapHeading(x_[kTheta]);
  P_ = Symmetrized(P);
  C_.setZero();
}

void PoseEkf::Restore(const Pose2& x, const AugmentedCovariance& P,
                      const Eigen::Vector2d& wheel_scale) {
  Reset(x, P.topLeftCorner<3, 3>());
  if (scale_states_ != WheelScaleStates::kNone) C_ = P.topRightCorner<3, 2>();
  if (scale_states_ == WheelScaleStates::kEstimate) {
    b_ = wheel_scale;
    P_scale_ = P.bottomRightCorner<2, 2>();
  }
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
  x_[kTheta] = WrapHeading(x_[kTheta]);
  if (scale_states_ != WheelScaleStates::kNone) {
    // [pose; b] = [F B; 0 I] [pose; b] + noise: the augmented F P F^T, expanded by blocks.
    const Eigen::Matrix3d& F = prediction.F;
    const Eigen::Matrix<double, 3, 2>& B = prediction.B;
    const Eigen::Matrix3d FCBt = F * C_ * B.transpose();
    const Eigen::Matrix3d P = F * P_ * F.transpose() + FCBt + FCBt.transpose() +
                              B * P_scale_ * B.transpose() + prediction.Q;
    P_ = Symmetrized(P);
    C_ = F * C_ + B * P_scale_;
  } else {
    const Eigen::Matrix3d P = prediction.F * P_ * prediction.F.transpose() + prediction.Q;
    P_ = Symmetrized(P);
  }
}

Eigen::MatrixXd PoseEkf::ScaleGain(const Eigen::LLT<Eigen::MatrixXd>& S,
                                   const Eigen::MatrixXd& H) const {
  if (scale_states_ != WheelScaleStates::kEstimate) return Eigen::MatrixXd::Zero(2, H.rows());
  return S.solve(H * C_).transpose();
}

void PoseEkf::ApplyUpdate(const StackedUpdate& update, const KalmanGain& gain,
                          const Eigen::MatrixXd& R, const Eigen::Matrix3d& P_prior) {
  x_ += gain.K * update.nu;
  x_[kTheta] = WrapHeading(x_[kTheta]);
  if (scale_states_ == WheelScaleStates::kNone) {
    P_ = JosephUpdate(P_prior, gain.K, update.H, R);
    return;
  }
  // Over (pose, b): gain [K; K_b] and H [H 0]; consider states have K_b = 0, so they keep P_b
  // and get C = (I - K H) C.
  const Eigen::MatrixXd K_b = ScaleGain(gain.S, update.H);
  b_ += K_b * update.nu;
  Eigen::MatrixXd augmented_gain(5, update.H.rows());
  augmented_gain << gain.K, K_b;
  AugmentedCovariance prior;
  prior << P_prior, C_, C_.transpose(), P_scale_;
  const AugmentedCovariance posterior = JosephUpdate(prior, augmented_gain, update.H, R);
  P_ = posterior.topLeftCorner<3, 3>();
  C_ = posterior.topRightCorner<3, 2>();
  P_scale_ = posterior.bottomRightCorner<2, 2>();
}

void PoseEkf::Predict(const VelocityOdometry& odometry, const VelocityNoiseOptions& noise) {
  Predict(PredictVelocityMotion(x_, odometry, noise));
}

CorrectionReport PoseEkf::Correct(std::span<const Measurement> measurements,
                                  double gate_probability) {
  CorrectionReport report;
  // (0) Validate, (1) linearise at the prior x, (2) gate each measurement alone on
  //     d^2 = nu_i^T (H_i P H_i^T + R_i)^-1 nu_i, (3) stack: nu (m), H (m x 3), R block
  //     diagonal (m x m).
  const std::optional<StackedUpdate> update = BuildStackedUpdate(
      measurements, [this](const Measurement& measurement) { return Linearize(measurement, x_); },
      P_, gate_probability, &report);
  if (!update) return report;

  // (4) Innovation covariance S = H P H^T + R and gain K = P H^T S^-1, by Cholesky.
  const std::optional<KalmanGain> gain = ComputeKalmanGain(P_, update->H, update->R);
  if (!gain) {
    report.rejected_invalid += update->measurements;
    return report;
  }
  report.nis = update->nu.dot(gain->S.solve(update->nu));

  // (5) State update x = x + K nu, theta wrapped, and the Joseph form
  //     P = (I - K H) P (I - K H)^T + K R K^T; with wheel-scale states the same over (pose, b).
  ApplyUpdate(*update, *gain, update->R, P_);
  report.fused = update->measurements;
  return report;
}

CorrectionReport PoseEkf::SplitCovarianceIntersection(std::span<const Measurement> group,
                                                      double gate_probability, double rho) {
  CorrectionReport report;
  // (0)-(3) as in Correct(), and the split validated: R_shared a split of R, the source (if
  //     any) well formed. Stacked, R is the independent noise R_i; R_s holds each member's
  //     R_shared and J_a P_o J_b^T between two members that carry one source.
  const std::optional<StackedUpdate> update = BuildStackedUpdate(
      group,
      [this](const Measurement& measurement) {
        std::optional<LinearizedRows> rows = Linearize(measurement, x_);
        if (rows && !AttachSharedPart(measurement, &*rows)) rows.reset();
        return rows;
      },
      P_, gate_probability, &report);
  if (!update) return report;
  const Eigen::LLT<Eigen::Matrix3d> P_llt(P_);
  if (P_llt.info() != Eigen::Success) {
    report.rejected_invalid += update->measurements;
    return report;
  }

  // (4) The weight: omega minimising the fused trace, P and R_s inflated by it.
  const SplitCiInflation inflation{P_, *update, rho};
  const double omega = inflation.BestOmega();
  const Eigen::Matrix3d P_ci = inflation.Prior(omega);
  const Eigen::MatrixXd R_ci = inflation.Noise(omega);

  // (5) A Kalman update with the inflated prior and noise; state and Joseph form as in
  //     Correct(). Only the pose block was inflated: the augmented bound [P_ci C; C^T P_b]
  //     holds when the peer's error is uncorrelated with our wheels' scale errors (see the
  //     class comment).
  const std::optional<KalmanGain> gain = ComputeKalmanGain(P_ci, update->H, R_ci);
  if (!gain) {
    report.rejected_invalid += update->measurements;
    return report;
  }
  report.nis = PlainNis(P_, *update);
  ApplyUpdate(*update, *gain, R_ci, P_ci);
  report.fused = update->measurements;
  return report;
}

CorrectionReport PoseEkf::CorrectBySplitCi(std::span<const Measurement> measurements,
                                           double gate_probability, const CiOptions& options) {
  const double rho = options.correlation_bound;
  if (!(rho >= 0.0 && rho <= 1.0)) {
    CorrectionReport refused;  // no bound to fuse them with
    refused.rejected_invalid = static_cast<int>(measurements.size());
    return refused;
  }
  if (options.one_weight_per_step) {
    return SplitCovarianceIntersection(measurements, gate_probability, rho);
  }
  CorrectionReport total;
  for (const std::vector<Measurement>& group :
       SplitCiGroups(measurements, options.joint_per_source)) {
    total += SplitCovarianceIntersection(group, gate_probability, rho);
  }
  return total;
}

}  // namespace swarm::estimation
