#include "common/config/sensors_options.h"

namespace swarm::config {
namespace {

std::string CheckSlip(const WheelSlip& slip, const FieldLocator& at) {
  FieldChecks check(at, slip);
  check.NonNegative("random_sigma", slip.random_sigma());
  check.Positive("left_scale", slip.left_scale());
  check.Positive("right_scale", slip.right_scale());
  return check.error();
}

std::string CheckLidar(const Lidar& lidar, const FieldLocator& at) {
  FieldChecks check(at, lidar);
  check.Positive("fov_deg", lidar.fov_deg());
  check.InRange("fov_deg", lidar.fov_deg(), 0.0, 360.0);
  check.Require(lidar.beams() >= 3, "beams",
                "must be >= 3 (got " + std::to_string(lidar.beams()) + ")");
  check.Positive("max_range_m", lidar.max_range_m());
  check.NonNegative("range_sigma_m", lidar.range_sigma_m());
  return check.error();
}

std::string CheckImu(const Imu& imu, const FieldLocator& at) {
  FieldChecks check(at, imu);
  check.NonNegative("yaw_sigma_rad", imu.yaw_sigma_rad());
  return check.error();
}

std::string CheckPeerFix(const PeerFix& fix, const std::set<int>& robot_ids,
                         const FieldLocator& at) {
  FieldChecks check(at, fix);
  check.Positive("period_s", fix.period_s());
  check.NonNegative("sigma_m", fix.sigma_m());
  for (int i = 0; i < fix.robots_size(); ++i) {
    check.Require(
        robot_ids.count(fix.robots(i)) > 0, "robots",
        "unknown robot " + std::to_string(fix.robots(i)) + " (list ids of the scenario's robots)",
        i);
  }
  return check.error();
}

std::string CheckPeerSensor(const PeerSensor& sensor, const FieldLocator& at) {
  FieldChecks check(at, sensor);
  check.Positive("range_m", sensor.range_m());
  check.Positive("fov_deg", sensor.fov_deg());
  check.InRange("fov_deg", sensor.fov_deg(), 0.0, 360.0);
  check.NonNegative("range_sigma_m", sensor.range_sigma_m());
  check.NonNegative("bearing_sigma_rad", sensor.bearing_sigma_rad());
  check.InRange("detection_probability", sensor.detection_probability(), 0.0, 1.0);
  return check.error();
}

}  // namespace

OptionsOrError<RobotModel> CreateRobotModelOptions(const RobotModel& proto,
                                                   const FieldLocator& at) {
  FieldChecks check(at, proto);
  check.Positive("wheel_radius_m", proto.wheel_radius_m());
  check.Positive("wheel_base_m", proto.wheel_base_m());
  check.Positive("body_radius_m", proto.body_radius_m());
  return check.Result(proto);
}

OptionsOrError<Sensors> CreateSensorsOptions(const Sensors& proto, const std::set<int>& robot_ids,
                                             const FieldLocator& at) {
  for (const std::string& error :
       {CheckSlip(proto.slip(), at.Nested(proto, "slip")),
        CheckLidar(proto.lidar(), at.Nested(proto, "lidar")),
        CheckImu(proto.imu(), at.Nested(proto, "imu")),
        CheckPeerFix(proto.peer_fix(), robot_ids, at.Nested(proto, "peer_fix")),
        CheckPeerSensor(proto.peer_sensor(), at.Nested(proto, "peer_sensor"))}) {
    if (!error.empty()) return {std::nullopt, error};
  }
  return {proto, ""};
}

}  // namespace swarm::config
