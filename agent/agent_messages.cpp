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

swarm_msg_PeerDetection ToDetectionMsg(int robot_id, const swarm_msg_PeerSighting& sighting,
                                       int64_t step, double stamp_s,
                                       const config::PeerSensor& sensor,
                                       const AgentPipeline& pipeline) {
  swarm_msg_PeerDetection msg{};
  msg.detector_id = robot_id;
  msg.target_id = sighting.target_id;
  msg.step = step;
  msg.stamp_s = stamp_s;
  msg.range_m = sighting.range_m;
  msg.bearing_rad = sighting.bearing_rad;
  msg.range_sigma_m = sensor.range_sigma_m();
  msg.bearing_sigma_rad = sensor.bearing_sigma_rad();
  msg.detector_x_m = pipeline.pose()[kX];
  msg.detector_y_m = pipeline.pose()[kY];
  msg.detector_theta_rad = pipeline.pose()[kTheta];
  dds::CovarianceToMsg(pipeline.covariance(), msg.detector_covariance);
  return msg;
}

swarm_msg_PoseEstimate ToEstimateMsg(int robot_id, int64_t step, double stamp_s,
                                     const AgentPipeline& pipeline,
                                     const std::vector<int32_t>& detected_ids) {
  swarm_msg_PoseEstimate msg{};
  msg.robot_id = robot_id;
  msg.step = step;
  msg.stamp_s = stamp_s;
  msg.x_m = pipeline.pose()[kX];
  msg.y_m = pipeline.pose()[kY];
  msg.theta_rad = pipeline.pose()[kTheta];
  dds::CovarianceToMsg(pipeline.covariance(), msg.covariance);
  msg.fused_total = pipeline.totals().fused;
  msg.gated_total = pipeline.totals().gated;
  msg.rejected_total = pipeline.totals().rejected;
  dds::BorrowSequence(msg.detected_ids, detected_ids);
  return msg;
}

void PublishMap(const dds::Writer<swarm_msg_OccupancyMap>& writer, int robot_id, int64_t step,
                const mapping::OccupancyGrid& grid) {
  std::vector<uint8_t> confidence(static_cast<size_t>(grid.width()) * grid.height());
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      confidence[static_cast<size_t>(y) * grid.width() + x] =
          static_cast<uint8_t>(grid.Confidence(Eigen::Vector2i(x, y)));
    }
  }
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
  writer.Write(msg);
}

void PublishCommsStats(const dds::Writer<swarm_msg_CommsStats>& writer, int robot_id, int64_t step,
                       const comms::VirtualChannel& channel, const StepTotals& totals) {
  std::vector<swarm_msg_CommsLink> links;
  for (const auto& [sender, counters] : channel.links()) {
    links.push_back({sender, counters.sent, counters.dropped, counters.delayed,
                     counters.late_fused, counters.too_old});
  }
  swarm_msg_CommsStats msg{};
  msg.robot_id = robot_id;
  msg.step = step;
  msg.replays = totals.replays;
  msg.replayed_steps = totals.replayed_steps;
  dds::BorrowSequence(msg.links, links);
  writer.Write(msg);
}

}  // namespace swarm::agent
