#include "monitor/sample_adapters.h"

#include "common/dds/sample_helpers.h"

namespace swarm::monitor {

TruthSample FromMsg(const swarm_msg_GroundTruth& msg) {
  return {msg.robot_id, msg.step, msg.stamp_s, Pose2(msg.x_m, msg.y_m, msg.theta_rad)};
}

EstimateSample FromMsg(const swarm_msg_PoseEstimate& msg) {
  return {msg.robot_id,
          msg.step,
          msg.stamp_s,
          Pose2(msg.x_m, msg.y_m, msg.theta_rad),
          dds::CovarianceFromMsg(msg.covariance),
          msg.fused_total,
          msg.gated_total,
          msg.rejected_total};
}

MapSample FromMsg(const swarm_msg_OccupancyMap& msg) {
  MapSample map;
  map.robot_id = msg.robot_id;
  map.step = msg.step;
  map.width_cells = msg.width_cells;
  map.height_cells = msg.height_cells;
  map.resolution_m = msg.resolution_m;
  map.origin_m = Eigen::Vector2d(msg.origin_x_m, msg.origin_y_m);
  map.occupied_threshold = msg.occupied_threshold;
  map.confidence.assign(msg.confidence._buffer, msg.confidence._buffer + msg.confidence._length);
  return map;
}

SensorSample FromMsg(const swarm_msg_SensorFrame& msg) {
  SensorSample frame;
  frame.robot_id = msg.robot_id;
  frame.step = msg.step;
  frame.stamp_s = msg.stamp_s;
  frame.lidar_angle_min_rad = msg.lidar_angle_min_rad;
  frame.lidar_angle_increment_rad = msg.lidar_angle_increment_rad;
  frame.lidar_ranges_m.assign(msg.lidar_ranges_m._buffer,
                              msg.lidar_ranges_m._buffer + msg.lidar_ranges_m._length);
  if (msg.has_peer_fix) {
    frame.peer_fix = PeerFixSample{Eigen::Vector2d(msg.peer_fix_x_m, msg.peer_fix_y_m),
                                   msg.peer_fix_sigma_m};
  }
  return frame;
}

DetectionSample FromMsg(const swarm_msg_PeerDetection& msg) {
  return {msg.detector_id, msg.target_id, msg.step, msg.stamp_s, msg.range_m, msg.bearing_rad};
}

}  // namespace swarm::monitor
