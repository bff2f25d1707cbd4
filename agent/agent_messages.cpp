#include "agent/agent_messages.h"

#include "common/dds/sample_helpers.h"

namespace swarm::agent {

estimation::WheelOdometry EncoderTracker::Increment(double left, double right) {
  if (!initialised) {
    initialised = true;
    left_rad = left;
    right_rad = right;
  }
  const estimation::WheelOdometry increment{left - left_rad, right - right_rad};
  left_rad = left;
  right_rad = right;
  return increment;
}

StepInput ToStepInput(const swarm_msg_SensorFrame& frame, EncoderTracker& encoders) {
  StepInput input;
  input.step = frame.step;
  input.stamp_s = frame.stamp_s;
  if (frame.odometry_kind == swarm_msg_ODOMETRY_VELOCITY) {
    input.velocity = estimation::VelocityOdometry{frame.velocity_m_s, frame.turn_rate_rad_s,
                                                  frame.velocity_interval_s};
  } else {
    input.odometry = encoders.Increment(frame.encoder_left_rad, frame.encoder_right_rad);
  }
  input.imu_yaw_rad = frame.imu_yaw_rad;
  input.has_imu = !frame.no_imu;
  for (uint32_t i = 0; i < frame.landmark_sightings._length; ++i) {
    const swarm_msg_LandmarkSighting& sighting = frame.landmark_sightings._buffer[i];
    input.landmarks.push_back(
        {sighting.landmark_id, Eigen::Vector2d(sighting.range_m, sighting.bearing_rad)});
  }
  input.scan.angle_min_rad = frame.lidar_angle_min_rad;
  input.scan.angle_increment_rad = frame.lidar_angle_increment_rad;
  input.scan.ranges_m.assign(frame.lidar_ranges_m._buffer,
                             frame.lidar_ranges_m._buffer + frame.lidar_ranges_m._length);
  if (frame.has_peer_fix) {
    input.peer_fix_xy_m = Eigen::Vector2d(frame.peer_fix_x_m, frame.peer_fix_y_m);
    input.peer_fix_sigma_m = frame.peer_fix_sigma_m;
  }
  return input;
}

OwnedSensorFrame Own(const swarm_msg_SensorFrame& frame) {
  OwnedSensorFrame owned;
  owned.sample = frame;
  owned.ranges.assign(frame.lidar_ranges_m._buffer,
                      frame.lidar_ranges_m._buffer + frame.lidar_ranges_m._length);
  owned.sightings.assign(frame.sightings._buffer, frame.sightings._buffer + frame.sightings._length);
  owned.landmark_sightings.assign(frame.landmark_sightings._buffer,
                                  frame.landmark_sightings._buffer + frame.landmark_sightings._length);
  dds::BorrowSequence(owned.sample.lidar_ranges_m, owned.ranges);
  dds::BorrowSequence(owned.sample.sightings, owned.sightings);
  dds::BorrowSequence(owned.sample.landmark_sightings, owned.landmark_sightings);
  return owned;
}

std::optional<PeerEstimate> FromEstimateMsg(const swarm_msg_PoseEstimate& msg) {
  PeerEstimate estimate;
  estimate.robot_id = msg.robot_id;
  estimate.step = msg.step;
  estimate.pose = Pose2(msg.x_m, msg.y_m, msg.theta_rad);
  estimate.covariance = dds::CovarianceFromMsg(msg.covariance);
  if (!estimate.pose.allFinite() || !estimate.covariance.allFinite()) return std::nullopt;
  estimate.detected_ids.assign(msg.detected_ids._buffer,
                               msg.detected_ids._buffer + msg.detected_ids._length);
  return estimate;
}

std::optional<DetectionOfUs> FromDetectionMsg(const swarm_msg_PeerDetection& msg) {
  DetectionOfUs detection;
  detection.detector_id = msg.detector_id;
  detection.step = msg.step;
  detection.range_bearing = Eigen::Vector2d(msg.range_m, msg.bearing_rad);
  detection.sensor_covariance =
      Eigen::Vector2d(msg.range_sigma_m * msg.range_sigma_m,
                      msg.bearing_sigma_rad * msg.bearing_sigma_rad)
          .asDiagonal();
  detection.detector_pose = Pose2(msg.detector_x_m, msg.detector_y_m, msg.detector_theta_rad);
  detection.detector_covariance = dds::CovarianceFromMsg(msg.detector_covariance);
  if (!detection.range_bearing.allFinite() || !detection.detector_pose.allFinite() ||
      !detection.detector_covariance.allFinite() || !detection.sensor_covariance.allFinite()) {
    return std::nullopt;
  }
  return detection;
}

swarm_msg_PeerDetection ToDetectionMsg(const OwnDetection& detection) {
  swarm_msg_PeerDetection msg{};
  msg.detector_id = detection.detector_id;
  msg.target_id = detection.target_id;
  msg.step = detection.step;
  msg.stamp_s = detection.stamp_s;
  msg.range_m = detection.range_m;
  msg.bearing_rad = detection.bearing_rad;
  msg.range_sigma_m = detection.range_sigma_m;
  msg.bearing_sigma_rad = detection.bearing_sigma_rad;
  msg.detector_x_m = detection.detector_pose[kX];
  msg.detector_y_m = detection.detector_pose[kY];
  msg.detector_theta_rad = detection.detector_pose[kTheta];
  dds::CovarianceToMsg(detection.detector_covariance, msg.detector_covariance);
  return msg;
}

swarm_msg_PoseEstimate ToEstimateMsg(const OwnEstimate& estimate) {
  swarm_msg_PoseEstimate msg{};
  msg.robot_id = estimate.robot_id;
  msg.step = estimate.step;
  msg.stamp_s = estimate.stamp_s;
  msg.x_m = estimate.pose[kX];
  msg.y_m = estimate.pose[kY];
  msg.theta_rad = estimate.pose[kTheta];
  dds::CovarianceToMsg(estimate.covariance, msg.covariance);
  msg.fused_total = estimate.fused_total;
  msg.gated_total = estimate.gated_total;
  msg.rejected_total = estimate.rejected_total;
  dds::BorrowSequence(msg.detected_ids, estimate.detected_ids);
  return msg;
}

std::vector<uint8_t> MapConfidence(const mapping::OccupancyGrid& grid) {
  std::vector<uint8_t> confidence(static_cast<size_t>(grid.width()) * grid.height());
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      confidence[static_cast<size_t>(y) * grid.width() + x] =
          static_cast<uint8_t>(grid.Confidence(Eigen::Vector2i(x, y)));
    }
  }
  return confidence;
}

swarm_msg_OccupancyMap ToMapMsg(int robot_id, int64_t step, const mapping::OccupancyGrid& grid,
                                const std::vector<uint8_t>& confidence) {
  swarm_msg_OccupancyMap msg{};
  msg.robot_id = robot_id;
  msg.step = step;
  msg.width_cells = grid.width();
  msg.height_cells = grid.height();
  msg.resolution_m = grid.options().resolution_m;
  msg.origin_x_m = grid.options().origin_m.x();
  msg.origin_y_m = grid.options().origin_m.y();
  msg.occupied_threshold = grid.options().occupied_threshold;
  dds::BorrowSequence(msg.confidence, confidence);
  return msg;
}

std::vector<swarm_msg_CommsLink> CommsLinks(const comms::VirtualChannel& channel) {
  std::vector<swarm_msg_CommsLink> links;
  for (const auto& [sender, counters] : channel.links()) {
    links.push_back({sender, counters.sent, counters.dropped, counters.delayed,
                     counters.late_fused, counters.too_old});
  }
  return links;
}

swarm_msg_CommsStats ToCommsStatsMsg(int robot_id, int64_t step, const StepTotals& totals,
                                     const std::vector<swarm_msg_CommsLink>& links) {
  swarm_msg_CommsStats msg{};
  msg.robot_id = robot_id;
  msg.step = step;
  msg.replays = totals.replays;
  msg.replayed_steps = totals.replayed_steps;
  dds::BorrowSequence(msg.links, links);
  return msg;
}

}  // namespace swarm::agent
