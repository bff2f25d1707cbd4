#include "agent/core/estimation/joint_pose_ekf.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "agent/core/estimation/measurement.h"
#include "agent/core/estimation/range_bearing.h"
#include "common/geometry/angle.h"

namespace swarm::estimation {

JointPoseEkf::JointPoseEkf(const std::vector<Pose2>& start_poses,
                           const std::vector<Eigen::Matrix3d>& start_covariances,
                           double wheel_scale_sigma, WheelScaleStates scale_states) {
  estimate_scale_ = wheel_scale_sigma > 0.0 && scale_states == WheelScaleStates::kEstimate;
  robots_ = static_cast<Eigen::Index>(start_poses.size());
  const Eigen::Index states = (wheel_scale_sigma > 0.0 ? 5 : 3) * robots_;
  x_ = Eigen::VectorXd::Zero(states);
  P_ = Eigen::MatrixXd::Zero(states, states);
  for (Eigen::Index i = 0; i < robots_; ++i) {
    x_.segment<3>(3 * i) = start_poses[static_cast<size_t>(i)];
    P_.block<3, 3>(3 * i, 3 * i) = start_covariances[static_cast<size_t>(i)];
  }
  if (wheel_scale_sigma > 0.0) {
    P_.bottomRightCorner(2 * robots_, 2 * robots_).diagonal().setConstant(
        wheel_scale_sigma * wheel_scale_sigma);
  }
}

void JointPoseEkf::Predict(int index, const MotionPrediction& prediction) {
  const Eigen::Index at = 3 * index;
  x_.segment<3>(at) = prediction.mean;
  x_[at + kTheta] = WrapAngle(x_[at + kTheta]);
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
  P_ = 0.5 * (P_ + P_.transpose());
}

void JointPoseEkf::Predict(int index, const VelocityOdometry& odometry,
                           const VelocityNoiseOptions& noise) {
  Predict(index, PredictVelocityMotion(pose(index), odometry, noise));
}

bool JointPoseEkf::Linearize(const JointObservation& o, Eigen::VectorXd* innovation,
                             Eigen::MatrixXd* jacobian) const {
  const int n = size();
  if (o.robot < 0 || o.robot >= n || !o.z.allFinite() || o.R.rows() != o.z.size() ||
      !IsValidCovariance(o.R)) {
    return false;
  }
  *jacobian = Eigen::MatrixXd::Zero(o.z.size(), x_.size());
  const Pose2 me = pose(o.robot);
  switch (o.kind) {
    case JointObservation::Kind::kHeading:
      if (o.z.size() != 1) return false;
      *innovation = Eigen::VectorXd::Constant(1, WrapAngle(o.z[0] - me[kTheta]));
      (*jacobian)(0, 3 * o.robot + kTheta) = 1.0;
      return true;
    case JointObservation::Kind::kPositionFix:
      if (o.z.size() != 2) return false;
      *innovation = o.z - me.head<2>();
      jacobian->block<2, 2>(0, 3 * o.robot) = Eigen::Matrix2d::Identity();
      return true;
    case JointObservation::Kind::kRangeBearing: {
      if (o.z.size() != 2 || o.other < 0 || o.other >= n || o.other == o.robot) return false;
      const Pose2 other = pose(o.other);
      if ((other.head<2>() - me.head<2>()).norm() < kMinPeerRange_m) return false;
      const RangeBearingLinearization l = LinearizeRangeBearing(me, other);
      *innovation = o.z - l.predicted;
      (*innovation)[1] = WrapAngle((*innovation)[1]);
      jacobian->block<2, 3>(0, 3 * o.robot) = l.by_detector;
      jacobian->block<2, 3>(0, 3 * o.other) = l.by_target;
      return true;
    }
  }
  return false;
}

CorrectionReport JointPoseEkf::Correct(std::span<const JointObservation> observations,
                                       double gate_probability) {
  CorrectionReport report;
  std::vector<Eigen::VectorXd> innovations;
  std::vector<Eigen::MatrixXd> jacobians;
  std::vector<const Eigen::MatrixXd*> covariances;
  Eigen::Index rows = 0;
  for (const JointObservation& o : observations) {
    Eigen::VectorXd nu;
    Eigen::MatrixXd H;
    if (!Linearize(o, &nu, &H) || o.R.rows() != nu.size() || o.R.cols() != nu.size()) {
      ++report.rejected_invalid;
      continue;
    }
    if (!WithinGate(nu, H * P_ * H.transpose() + o.R, gate_probability)) {
      ++report.gated;
      continue;
    }
    rows += nu.size();
    innovations.push_back(std::move(nu));
    jacobians.push_back(std::move(H));
    covariances.push_back(&o.R);
  }
  if (innovations.empty()) return report;
  Eigen::VectorXd nu(rows);
  Eigen::MatrixXd H(rows, x_.size());
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(rows, rows);
  Eigen::Index row = 0;
  for (size_t i = 0; i < innovations.size(); ++i) {
    const Eigen::Index m = innovations[i].size();
    nu.segment(row, m) = innovations[i];
    H.middleRows(row, m) = jacobians[i];
    R.block(row, row, m, m) = *covariances[i];
    row += m;
  }
  const Eigen::MatrixXd PHt = P_ * H.transpose();
  const Eigen::LLT<Eigen::MatrixXd> S(H * PHt + R);
  if (S.info() != Eigen::Success) {
    report.rejected_invalid += static_cast<int>(innovations.size());
    return report;
  }
  Eigen::MatrixXd K = S.solve(PHt.transpose()).transpose();
  // Schmidt (unless estimated): the scale errors are considered, their gain rows zero. The
  // Joseph form below is exact for any gain, so P stays the true covariance of that one.
  if (has_scale_errors() && !estimate_scale_) K.bottomRows(2 * robots_).setZero();
  report.nis = nu.dot(S.solve(nu));
  x_ += K * nu;
  for (int i = 0; i < size(); ++i) x_[3 * i + kTheta] = WrapAngle(x_[3 * i + kTheta]);
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(x_.size(), x_.size()) - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  report.fused = static_cast<int>(innovations.size());
  return report;
}

}  // namespace swarm::estimation
