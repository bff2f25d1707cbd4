#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "agent/core/estimation/measurement.h"
#include "common/geometry/angle.h"

// The parts every Kalman-type correction here is made of, in the order it uses them:
// validate and linearise each measurement, gate it, stack the rest (BuildStackedUpdate), the
// gain (ComputeKalmanGain), the Joseph-form covariance (JosephUpdate).
namespace swarm::estimation {

// What one correction did with its batch.
struct CorrectionReport {
  int fused = 0;             // measurements stacked into the update
  int gated = 0;             // failed the chi-square gate, skipped
  int rejected_invalid = 0;  // non-finite, inconsistent dimensions or R not SPD, skipped
  // Normalised innovation squared of the stacked update (CI per measurement: the sum of its
  // updates' NIS).
  double nis = 0;

  CorrectionReport& operator+=(const CorrectionReport& other) {
    fused += other.fused;
    gated += other.gated;
    rejected_invalid += other.rejected_invalid;
    nis += other.nis;
    return *this;
  }
};

// One valid measurement's rows, linearised at the prior x (n states).
struct LinearizedRows {
  Eigen::VectorXd nu;                  // innovation z - h(x) (m), angular rows wrapped
  Eigen::MatrixXd H;                   // d h / d x at x (m x n)
  const Eigen::MatrixXd* R = nullptr;  // noise covariance (m x m), SPD; outlives the update
  bool gate = true;                    // subject to the chi-square gate
  // Split CI only: the part of *R that may be correlated with the estimate (m x m, a split of
  // R: both it and R - R_shared positive semi-definite). Empty: all of R is independent noise.
  Eigen::MatrixXd R_shared;
  // Split CI only: the peer estimate R_shared comes from, if any. Rows of one source are
  // correlated with each other through it (J_i P_o J_j^T); null for none.
  const Measurement::SharedSource* source = nullptr;
};

// The accepted measurements of one correction, stacked (m rows in all):
//   nu = [nu_1; ...; nu_k],  H = [H_1; ...; H_k],  R = diag(R_1 - R_shared_1, ...),
// and R_shared with each row's R_shared on its diagonal block and J_i P_o J_j^T between two
// rows i != j of the same source. Without shared parts R = diag(R_1, ..., R_k).
struct StackedUpdate {
  Eigen::VectorXd nu;
  Eigen::MatrixXd H;
  Eigen::MatrixXd R;         // the noise independent of the estimate (m x m)
  Eigen::MatrixXd R_shared;  // m x m; empty when no row has a shared part
  int measurements = 0;      // k
};

// Stacks `rows` (non-empty, all with H of one width) as StackedUpdate describes.
StackedUpdate StackRows(const std::vector<LinearizedRows>& rows);

// Validates, linearises, gates and stacks one batch at one prior whose covariance is `P`
// (n x n). `linearize(observation)` returns the rows of a valid observation, or nullopt: counted
// in `report` as rejected_invalid. Rows with their gate on are gated on their own,
// d^2 = nu^T (H P H^T + R)^-1 nu against the chi-square quantile of their dimension at
// `gate_probability` in (0, 1] (1: open): counted as gated. nullopt when no row is left.
template <typename Batch, typename Linearize, typename Covariance>
std::optional<StackedUpdate> BuildStackedUpdate(const Batch& batch, const Linearize& linearize,
                                                const Covariance& P, double gate_probability,
                                                CorrectionReport* report) {
  std::vector<LinearizedRows> accepted;
  accepted.reserve(std::size(batch));
  for (const auto& observation : batch) {
    std::optional<LinearizedRows> rows = linearize(observation);
    if (!rows) {
      ++report->rejected_invalid;
      continue;
    }
    if (rows->gate &&
        !WithinGate(rows->nu, rows->H * P * rows->H.transpose() + *rows->R, gate_probability)) {
      ++report->gated;
      continue;
    }
    accepted.push_back(std::move(*rows));
  }
  if (accepted.empty()) return std::nullopt;
  return StackRows(accepted);
}

// The gain of a stacked update with prior covariance P (n x n), H (m x n) and noise R (m x m):
// K = P H^T S^-1 with S = H P H^T + R, solved by Cholesky (no explicit inverse).
struct KalmanGain {
  Eigen::MatrixXd K;              // n x m
  Eigen::LLT<Eigen::MatrixXd> S;  // the factored innovation covariance
};

// nullopt when S is not positive definite, which only a P that lost definiteness can cause
// (R is SPD): the caller refuses the update rather than corrupt the state.
template <typename Covariance>
std::optional<KalmanGain> ComputeKalmanGain(const Covariance& P, const Eigen::MatrixXd& H,
                                            const Eigen::MatrixXd& R) {
  const Eigen::MatrixXd PHt = P * H.transpose();
  KalmanGain gain{Eigen::MatrixXd(), Eigen::LLT<Eigen::MatrixXd>(H * PHt + R)};
  if (gain.S.info() != Eigen::Success) return std::nullopt;
  gain.K = gain.S.solve(PHt.transpose()).transpose();
  return gain;
}

// 0.5 (P + P^T), computed into a new matrix (in place it would read half-updated entries).
template <typename Matrix>
Matrix Symmetrized(const Matrix& P) {
  return 0.5 * (P + P.transpose());
}

// The Joseph form of an update's covariance, symmetrised:
//   P+ = (I - K H) P (I - K H)^T + K R K^T
// for the prior `P` (n x n), noise `R` (m x m) and a gain `K` (n x m) of any value: P+ is the
// covariance of the estimate x + K nu for that gain (a Schmidt gain with zero rows included)
// and stays symmetric positive definite under rounding, unlike (I - K H) P. `H` (m x k, k <= n)
// observes the first k states; the others do not enter h.
template <typename Covariance>
Covariance JosephUpdate(const Covariance& P, const Eigen::MatrixXd& K, const Eigen::MatrixXd& H,
                        const Eigen::MatrixXd& R) {
  Covariance I_KH = Covariance::Identity(P.rows(), P.cols());
  I_KH.leftCols(H.cols()) -= K * H;
  const Covariance posterior = I_KH * P * I_KH.transpose() + K * R * K.transpose();
  return Symmetrized(posterior);
}

// A state's heading `angle_rad` [rad] in [-pi, pi): unchanged when it already is there, since
// WrapAngle may move an in-range angle by an ulp and an update that does not turn the heading
// must leave it exact.
inline double WrapHeading(double angle_rad) {
  return (angle_rad >= -std::numbers::pi && angle_rad < std::numbers::pi) ? angle_rad
                                                                          : WrapAngle(angle_rad);
}

}  // namespace swarm::estimation
