#include "agent/core/estimation/range_bearing.h"

#include <cmath>

#include "common/geometry/angle.h"

namespace swarm::estimation {

RangeBearingLinearization LinearizeRangeBearing(const Pose2& detector, const Pose2& target) {
  const double dx = target[kX] - detector[kX];
  const double dy = target[kY] - detector[kY];
  const double q = dx * dx + dy * dy;
  const double range = std::sqrt(q);
  RangeBearingLinearization result;
  result.predicted = Eigen::Vector2d(range, WrapAngle(std::atan2(dy, dx) - detector[kTheta]));
  // d range = (dx, dy) / r; d bearing = (-dy, dx) / q (w.r.t. the target), opposite for the
  // detector's position, and -1 for the detector's heading.
  result.by_target << dx / range, dy / range, 0.0,  //
      -dy / q, dx / q, 0.0;
  result.by_detector << -dx / range, -dy / range, 0.0,  //
      dy / q, -dx / q, -1.0;
  return result;
}

namespace {

bool FarEnough(const Pose2& a, const Pose2& b) {
  return (a.head<2>() - b.head<2>()).norm() >= kMinPeerRange_m;
}

// A measurement whose model always fails validation: counted as invalid by the filter.
Measurement Invalid(std::string source) {
  Measurement measurement;
  measurement.source = std::move(source);
  measurement.z = Eigen::VectorXd::Constant(2, std::nan(""));
  measurement.R = Eigen::Matrix2d::Identity();
  return measurement;
}

// Which end of the sighting we are. The other robot's uncertainty enters through the
// Jacobian of its own end; our end is what the filter linearises.
enum class OurEnd { kTarget, kDetector };

Measurement MakeSightingMeasurement(const PeerSightingInput& input, const Pose2& own_pose,
                                    std::string source, OurEnd our_end) {
  if (!input.other_pose.allFinite() || !own_pose.allFinite() ||
      !FarEnough(input.other_pose, own_pose) || input.range_bearing[0] < kMinPeerRange_m) {
    return Invalid(std::move(source));
  }
  const bool we_detect = our_end == OurEnd::kDetector;
  const Pose2 other = input.other_pose;
  // h(detector, target) with us at the right end.
  const auto linearize = [other, we_detect](const Pose2& us) {
    return we_detect ? LinearizeRangeBearing(us, other) : LinearizeRangeBearing(other, us);
  };
  const RangeBearingLinearization at_estimate = linearize(own_pose);
  const Eigen::Matrix<double, 2, 3>& by_other =
      we_detect ? at_estimate.by_target : at_estimate.by_detector;
  Measurement measurement;
  measurement.source = std::move(source);
  measurement.z = input.range_bearing;
  measurement.R_shared = by_other * input.other_covariance * by_other.transpose();
  measurement.shared_source =
      Measurement::SharedSource{other, input.other_covariance, Eigen::MatrixXd(by_other)};
  measurement.R = input.sensor_covariance + measurement.R_shared;
  measurement.angular_rows = {1};
  measurement.model = [other, we_detect, linearize](const Pose2& x) {
    if (!FarEnough(other, x)) return Linearization{};
    const RangeBearingLinearization l = linearize(x);
    return Linearization{l.predicted, we_detect ? l.by_detector : l.by_target};
  };
  return measurement;
}

}  // namespace

Measurement MakeTargetSideMeasurement(const PeerSightingInput& input, const Pose2& own_pose,
                                      std::string source) {
  return MakeSightingMeasurement(input, own_pose, std::move(source), OurEnd::kTarget);
}

Measurement MakeDetectorSideMeasurement(const PeerSightingInput& input, const Pose2& own_pose,
                                        std::string source) {
  return MakeSightingMeasurement(input, own_pose, std::move(source), OurEnd::kDetector);
}

}  // namespace swarm::estimation
