#include "agent/core/estimation/joint_pose_ekf.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <optional>

#include "agent/core/estimation/measurement.h"
#include "agent/core/estimation/range_bearing.h"
#include "agent/core/estimation/stacked_update.h"
#include "common/geometry/angle.h"

namespace swarm::estimation {

JointPoseEkf::JointPoseEkf(const std::vector<Pose2>& start_poses,
                           const std::vector<Eigen::Matrix3d>& start_covariances,
                           double wheel_scale_sigma, WheelScaleStates scale_states) {
  scale_states_ = wheel_scale_sigma > 0.0 ? scale_states : WheelScaleStates::kNone;
  robots_ = static_cast<Eigen::Index>(start_poses.size());
  const Eigen::Index states = (has_scale_errors() ? 5 : 3) * robots_;
  x_ = Eigen::VectorXd::Zero(states);
  P_ = Eigen::MatrixXd::Zero(states, states);
  for (Eigen::Index i = 0; i < robots_; ++i) {
    x_.segment<3>(3 * i) = start_poses[static_cast<size_t>(i)];
    P_.block<3, 3>(3 * i, 3 * i) = start_covariances[static_cast<size_t>(i)];
  }
  if (has_scale_errors()) {
    P_.bottomRightCorner(2 * robots_, 2 * robots_).diagonal().setConstant(
        wheel_scale_sigma * wheel_scale_sigma);
  }
}

void JointPoseEkf::Predict(int index, const MotionPrediction& prediction) {
  const Eigen::Index at = 3 * index;
  x_.segment<3>(at) = prediction.mean;
  x_[at + kTheta] = WrapHeading(x_[at + kTheta]);
  // Only robot `index` moves: pose_i = F pose_i + B b_i (+ noise), B = G diag(travel), so
  // its rows and columns get [F B], its block also Q.
  if (has_scale_errors()) {
    const Eigen::Matrix<double, 3, 2>& B = prediction.B;
    const Eigen::Index bias = scale_at(index);
    const Eigen::MatrixXd rows =
        prediction.F * P_.middleRows(at, 3) + B * P_.middleRows(bias, 2);
    P_.middleRows(at, 3) = rows;
    const Eigen::MatrixXd cols =
        P_.middleCols(at, 3) * prediction.F.transpose() + P_.middleCols(bias, 2) * B.transpose();
    P_.middleCols(at, 3) = cols;
  } else {
    P_.middleRows(at, 3) = prediction.F * P_.middleRows(at, 3);
    P_.middleCols(at, 3) = P_.middleCols(at, 3) * prediction.F.transpose();
  }
  P_.block<3, 3>(at, at) += prediction.Q;
  P_ = Symmetrized(P_);
}

void JointPoseEkf::Predict(int index, const VelocityOdometry& odometry,
                           const VelocityNoiseOptions& noise) {
  Predict(index, PredictVelocityMotion(pose(index), odometry, noise));
}

std::optional<LinearizedRows> JointPoseEkf::Linearize(const JointObservation& o) const {
  const int n = size();
  if (o.robot < 0 || o.robot >= n || !o.z.allFinite() || o.R.rows() != o.z.size() ||
      !IsValidCovariance(o.R)) {
    return std::nullopt;
  }
  LinearizedRows rows;
  rows.H = Eigen::MatrixXd::Zero(o.z.size(), x_.size());
  rows.R = &o.R;
  const Pose2 me = pose(o.robot);
  switch (o.kind) {
    case JointObservation::Kind::kHeading:
      if (o.z.size() != 1) return std::nullopt;
      rows.nu = Eigen::VectorXd::Constant(1, WrapAngle(o.z[0] - me[kTheta]));
      rows.H(0, 3 * o.robot + kTheta) = 1.0;
      return rows;
    case JointObservation::Kind::kPositionFix:
      if (o.z.size() != 2) return std::nullopt;
      rows.nu = o.z - me.head<2>();
      rows.H.block<2, 2>(0, 3 * o.robot) = Eigen::Matrix2d::Identity();
      return rows;
    case JointObservation::Kind::kRangeBearing: {
      if (o.z.size() != 2 || o.other < 0 || o.other >= n || o.other == o.robot) {
        return std::nullopt;
      }
      const Pose2 other = pose(o.other);
      if ((other.head<2>() - me.head<2>()).norm() < kMinPeerRange_m) return std::nullopt;
      const RangeBearingLinearization l = LinearizeRangeBearing(me, other);
      rows.nu = o.z - l.predicted;
      rows.nu[1] = WrapAngle(rows.nu[1]);
      rows.H.block<2, 3>(0, 3 * o.robot) = l.by_detector;
      rows.H.block<2, 3>(0, 3 * o.other) = l.by_target;
      return rows;
    }
  }
  return std::nullopt;
}

CorrectionReport JointPoseEkf::Correct(std::span<const JointObservation> observations,
                                       double gate_probability) {
  CorrectionReport report;
  const std::optional<StackedUpdate> update = BuildStackedUpdate(
      observations, [this](const JointObservation& o) { return Linearize(o); }, P_,
      gate_probability, &report);
  if (!update) return report;
  std::optional<KalmanGain> gain = ComputeKalmanGain(P_, update->H, update->R);
  if (!gain) {
    report.rejected_invalid += update->measurements;
    return report;
  }
  // Schmidt (unless estimated): the scale errors are considered, their gain rows zero. The
  // Joseph form below is exact for any gain, so P stays the true covariance of that one.
  if (scale_states_ == WheelScaleStates::kConsider) gain->K.bottomRows(2 * robots_).setZero();
  const Eigen::MatrixXd& K = gain->K;
  report.nis = update->nu.dot(gain->S.solve(update->nu));
  x_ += K * update->nu;
  for (int i = 0; i < size(); ++i) x_[3 * i + kTheta] = WrapHeading(x_[3 * i + kTheta]);
  P_ = JosephUpdate(P_, K, update->H, update->R);
  report.fused = update->measurements;
  return report;
}

}  // namespace swarm::estimation
