#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry/diff_drive.h"

namespace swarm::estimation {

// h(x) and dh/dx at one state; rows = measurement dimension, 3 columns (x, y, theta).
struct Linearization {
  Eigen::VectorXd predicted;
  Eigen::MatrixXd jacobian;
};

// One observation of the pose, evaluated at whatever estimate the filter holds when it corrects.
// Everything available at a step is collected and fused in one stacked correction.
struct Measurement {
  std::string source;             // "imu", "peer_fix", "peer:3", ...: for counting and logs
  Eigen::VectorXd z;              // observed value, dimension m
  Eigen::MatrixXd R;              // m x m observation covariance, symmetric positive definite
  std::vector<int> angular_rows;  // rows of z that are angles: innovation wrapped to [-pi, pi)
  bool gate = true;               // apply the chi-square gate
  // The part of R that may be correlated with our estimate (a peer's uncertainty carried
  // through its Jacobian); empty when all of R is independent sensor noise. Split covariance
  // intersection weighs only this part (R_shared <= R).
  Eigen::MatrixXd R_shared;
  // Where R_shared comes from when it is another robot's estimate (x_o, P_o) carried through
  // J = d h / d x_o: R_shared = J P_o J^T. Two measurements with the same source (equal pose
  // and covariance: one peer's estimate of one step, reached both as its detection of us and
  // as our sighting of it) share that error, correlated by J_i P_o J_j^T, and are fused as one.
  struct SharedSource {
    Pose2 pose;
    Eigen::Matrix3d covariance;
    Eigen::MatrixXd jacobian;  // m x 3
  };
  std::optional<SharedSource> shared_source;
  std::function<Linearization(const Pose2&)> model;
};

// Whether `a` and `b` are one peer estimate (exact comparison on purpose: one peer's estimate
// of one step arrives by two routes with the same bits; anything else is another estimate,
// whose correlation with this one is unknown).
bool SameSharedSource(const Measurement::SharedSource& a, const Measurement::SharedSource& b);

// Absolute yaw `yaw_rad` [rad] with standard deviation `sigma_rad` > 0. H = [0 0 1].
Measurement MakeHeadingMeasurement(double yaw_rad, double sigma_rad);

// Absolute position `xy_m` [m] in the world with SPD `covariance` [m^2]. H = [I2 0].
Measurement MakePositionFix(const Eigen::Vector2d& xy_m, const Eigen::Matrix2d& covariance,
                            std::string source);

// Full pose `pose` with SPD `covariance`. H = I3; the theta row is angular.
Measurement MakePoseFix(const Pose2& pose, const Eigen::Matrix3d& covariance, std::string source);

// Value below which a chi-square variable with `dof` >= 1 degrees of freedom falls with
// `probability`. Returns +inf for `probability` >= 1 (gate open) and 0 for `probability` <= 0.
double ChiSquareQuantile(int dof, double probability);

// Relative asymmetry tolerated in a covariance: those from the wire are rounded.
inline constexpr double kCovarianceSymmetryTolerance = 1e-9;

// A usable measurement covariance: square, non-empty, finite, symmetric to
// kCovarianceSymmetryTolerance and positive definite.
bool IsValidCovariance(const Eigen::MatrixXd& covariance);

// The chi-square gate of one measurement: its innovation `nu` passes when nu^T S^-1 nu, with S
// its innovation covariance (H P H^T + R), is within the `probability` quantile for nu's
// dimension. Fails too when S cannot be factored or the distance is not finite.
bool WithinGate(const Eigen::VectorXd& nu, const Eigen::MatrixXd& S, double probability);

}  // namespace swarm::estimation
