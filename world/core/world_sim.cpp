#include "world/core/world_sim.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "common/geometry/angle.h"
#include "world/core/random_streams.h"

namespace swarm::world {
namespace {

// Stream names are part of the reproducibility contract: renaming one changes its noise.
constexpr std::string_view kLidarStream = "lidar";
constexpr std::string_view kSlipStream = "wheel_slip";
constexpr std::string_view kImuStream = "imu";
constexpr std::string_view kPeerFixStream = "peer_fix";
constexpr std::string_view kPeerSensorStream = "peer_sensor";
constexpr std::string_view kAutopilotStream = "autopilot";

// Collects the first failed check as "<field>: <what> (<hint>)".
class Checker {
 public:
  void Positive(std::string_view field, double value) {
    if (!(std::isfinite(value) && value > 0.0)) Fail(field, value, "must be positive and finite");
  }
  void NonNegative(std::string_view field, double value) {
    if (!(std::isfinite(value) && value >= 0.0)) {
      Fail(field, value, "must be finite and >= 0");
    }
  }
  void Require(bool ok, const std::string& message) {
    if (!ok && error_.empty()) error_ = message;
  }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

 private:
  void Fail(std::string_view field, double value, std::string_view rule) {
    if (!error_.empty()) return;
    std::ostringstream out;
    out << field << " = " << value << " (" << rule << ")";
    error_ = out.str();
  }
  std::string error_;
};

std::string Describe(const Pose2& pose) {
  std::ostringstream out;
  out << "(" << pose[kX] << ", " << pose[kY] << ")";
  return out.str();
}

// The numeric options, field by field; the first failure is kept in `check`.
void CheckOptionRanges(const WorldOptions& options, Checker& check) {
  check.Positive("step_s", options.step_s);
  check.Positive("geometry.wheel_radius_m", options.geometry.wheel_radius_m);
  check.Positive("geometry.wheel_base_m", options.geometry.wheel_base_m);
  check.Positive("robot_radius_m", options.robot_radius_m);

  const LidarOptions& lidar = options.lidar;
  check.Positive("lidar.fov_rad", lidar.fov_rad);
  check.Require(!(lidar.fov_rad > 2.0 * std::numbers::pi),
                "lidar.fov_rad exceeds 2 pi (the fan would overlap itself)");
  check.Require(lidar.beams >= 2, "lidar.beams = " + std::to_string(lidar.beams) +
                                      " (need at least 2 to span the field of view)");
  check.NonNegative("lidar.min_range_m", lidar.min_range_m);
  check.Positive("lidar.max_range_m", lidar.max_range_m);
  check.Require(!(lidar.max_range_m <= lidar.min_range_m),
                "lidar.max_range_m must exceed lidar.min_range_m");
  check.NonNegative("lidar.range_sigma_m", lidar.range_sigma_m);

  check.NonNegative("slip.random_sigma", options.slip.random_sigma);
  check.Positive("slip.left_scale", options.slip.left_scale);
  check.Positive("slip.right_scale", options.slip.right_scale);
  check.NonNegative("imu.yaw_sigma_rad", options.imu.yaw_sigma_rad);
  check.Positive("peer_fix.period_s", options.peer_fix.period_s);
  check.NonNegative("peer_fix.sigma_m", options.peer_fix.sigma_m);
  check.Positive("peer_sensor.range_m", options.peer_sensor.range_m);
  check.Positive("peer_sensor.fov_rad", options.peer_sensor.fov_rad);
  check.NonNegative("peer_sensor.range_sigma_m", options.peer_sensor.range_sigma_m);
  check.NonNegative("peer_sensor.bearing_sigma_rad", options.peer_sensor.bearing_sigma_rad);
  check.NonNegative("peer_sensor.detection_probability", options.peer_sensor.detection_probability);

  const AutopilotOptions& pilot = options.autopilot;
  check.Positive("autopilot.max_wheel_speed_rad_s", pilot.max_wheel_speed_rad_s);
  check.Positive("autopilot.stop_distance_m", pilot.stop_distance_m);
  check.Positive("autopilot.clear_distance_m", pilot.clear_distance_m);
  check.Require(!(pilot.clear_distance_m <= pilot.stop_distance_m),
                "autopilot.clear_distance_m must exceed autopilot.stop_distance_m (else the "
                "robot never leaves a spin)");
  check.NonNegative("autopilot.steering_gain", pilot.steering_gain);
  check.NonNegative("autopilot.jitter_rad_s", pilot.jitter_rad_s);
  check.NonNegative("autopilot.min_valid_range_m", pilot.min_valid_range_m);
  check.Positive("autopilot.no_return_distance_m", pilot.no_return_distance_m);
}

// Each robot: a valid unique id, a finite start inside the arena, clear of the walls and of
// the robots before it. "" or the first problem.
std::string ValidateRobots(const WorldOptions& options, const Arena& arena,
                           const std::vector<RobotSpec>& robots) {
  if (robots.empty()) return "robots: empty (give at least one robot)";
  const std::vector<Segment> segments = arena.AllSegments();
  const double radius = options.robot_radius_m;
  for (size_t i = 0; i < robots.size(); ++i) {
    const std::string field = "robots[" + std::to_string(i) + "]";
    const RobotSpec& robot = robots[i];
    if (robot.id < 0) return field + ".id = " + std::to_string(robot.id) + " (must be >= 0)";
    if (!robot.start.allFinite()) return field + ".start is not finite (give x, y, yaw in m, rad)";
    const Eigen::Vector2d position = robot.start.head<2>();
    if (std::abs(position.x()) >= arena.half_extent_m ||
        std::abs(position.y()) >= arena.half_extent_m) {
      return field + ".start " + Describe(robot.start) + " is outside the arena (move it inside)";
    }
    for (const Segment& segment : segments) {
      const double distance = DistanceToSegment(position, segment);
      if (distance < radius) {
        std::ostringstream out;
        out << field << ".start " << Describe(robot.start) << " is " << distance
            << " m from a wall, closer than robot_radius_m " << radius
            << " (move the start pose into free space)";
        return out.str();
      }
    }
    for (size_t j = 0; j < i; ++j) {
      if (robots[j].id == robot.id) {
        return field + ".id = " + std::to_string(robot.id) + " duplicates robots[" +
               std::to_string(j) + "].id (ids name the random streams; make them unique)";
      }
      const double separation = (robots[j].start.head<2>() - position).norm();
      if (separation < 2.0 * radius) {
        std::ostringstream out;
        out << field << ".start " << Describe(robot.start) << " overlaps robots[" << j
            << "] (centres " << separation << " m apart, need " << 2.0 * radius << ")";
        return out.str();
      }
    }
  }
  return "";
}

}  // namespace

std::string ValidateWorldOptions(const WorldOptions& options, const Arena& arena,
                                 const std::vector<RobotSpec>& robots) {
  Checker check;
  CheckOptionRanges(options, check);
  if (check.failed()) return check.error();
  return ValidateRobots(options, arena, robots);
}

WorldSim::WorldSim(Arena arena, std::vector<RobotSpec> robots, WorldOptions options)
    : arena_(std::move(arena)),
      segments_(arena_.AllSegments()),
      robots_(std::move(robots)),
      options_(std::move(options)) {
  const std::string error = ValidateWorldOptions(options_, arena_, robots_);
  if (!error.empty()) throw std::invalid_argument(error);

  true_poses_.reserve(robots_.size());
  robot_state_.reserve(robots_.size());
  for (const RobotSpec& robot : robots_) {
    Pose2 start = robot.start;
    start[kTheta] = WrapAngle(start[kTheta]);
    true_poses_.push_back(start);
    robot_state_.push_back(RobotState{
        StochasticWanderer(options_.autopilot,
                           MakeStream(options_.seed, robot.id, kAutopilotStream)),
        MakeStream(options_.seed, robot.id, kLidarStream),
        MakeStream(options_.seed, robot.id, kSlipStream),
        MakeStream(options_.seed, robot.id, kImuStream),
        MakeStream(options_.seed, robot.id, kPeerFixStream),
        MakeStream(options_.seed, robot.id, kPeerSensorStream),
        /*encoder_left_rad=*/0.0,
        /*encoder_right_rad=*/0.0,
        /*last_scan=*/{},
        /*blocked_steps=*/0,
    });
  }
  initial_frames_.reserve(robots_.size());
  for (size_t i = 0; i < robots_.size(); ++i) initial_frames_.push_back(Sense(i, false));
}

bool WorldSim::Collides(size_t index, const Pose2& candidate) const {
  const Eigen::Vector2d position = candidate.head<2>();
  const double radius = options_.robot_radius_m;
  for (const Segment& segment : segments_) {
    if (DistanceToSegment(position, segment) < radius) return true;
  }
  for (size_t other = 0; other < true_poses_.size(); ++other) {
    if (other == index) continue;
    if ((true_poses_[other].head<2>() - position).squaredNorm() < 4.0 * radius * radius) {
      return true;
    }
  }
  return false;
}

SensorFrame WorldSim::Sense(size_t index, bool peer_fix_due) {
  RobotState& state = robot_state_[index];
  const Pose2& pose = true_poses_[index];

  disc_scratch_.clear();
  for (size_t other = 0; other < true_poses_.size(); ++other) {
    if (other == index) continue;
    disc_scratch_.push_back({true_poses_[other].head<2>(), options_.robot_radius_m});
  }

  SensorFrame frame;
  frame.robot_id = robots_[index].id;
  frame.step = step_;
  frame.stamp_s = time_s();
  frame.encoder_left_rad = state.encoder_left_rad;
  frame.encoder_right_rad = state.encoder_right_rad;
  frame.imu_yaw_rad = SimulateImuYaw(pose[kTheta], options_.imu, state.imu_rng);
  frame.lidar_ranges_m =
      SimulateLidar(segments_, disc_scratch_, pose, options_.lidar, state.lidar_rng);
  peer_fix_due = peer_fix_due && robots_[index].absolute_fix;
  frame.has_peer_fix = peer_fix_due;
  frame.peer_fix_xy_m = peer_fix_due ? SimulatePeerFix(pose, options_.peer_fix, state.peer_fix_rng)
                                     : Eigen::Vector2d::Zero();
  frame.peer_fix_sigma_m = options_.peer_fix.sigma_m;
  if (options_.peer_sensor.enabled) frame.sightings = SensePeers(index, state.peer_sensor_rng);
  state.last_scan = frame.lidar_ranges_m;
  return frame;
}

std::vector<PeerSighting> WorldSim::SensePeers(size_t index, std::mt19937_64& rng) const {
  const PeerSensorOptions& sensor = options_.peer_sensor;
  const Pose2& me = true_poses_[index];
  std::normal_distribution<double> range_noise(0.0, sensor.range_sigma_m);
  std::normal_distribution<double> bearing_noise(0.0, sensor.bearing_sigma_rad);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<PeerSighting> sightings;
  for (size_t other = 0; other < true_poses_.size(); ++other) {
    if (other == index) continue;
    const Eigen::Vector2d delta = true_poses_[other].head<2>() - me.head<2>();
    const double range = delta.norm();
    const double bearing = WrapAngle(std::atan2(delta.y(), delta.x()) - me[kTheta]);
    // Every candidate draws the same numbers whether seen or not, so one robot's visibility
    // does not shift another's noise.
    const double range_draw = range_noise(rng);
    const double bearing_draw = bearing_noise(rng);
    const double detection_draw = uniform(rng);
    if (range > sensor.range_m || std::abs(bearing) > 0.5 * sensor.fov_rad) continue;
    if (detection_draw >= sensor.detection_probability) continue;
    if (!LineOfSight(segments_, me.head<2>(), true_poses_[other].head<2>())) continue;
    sightings.push_back({robots_[other].id, std::max(0.0, range + range_draw),
                         WrapAngle(bearing + bearing_draw)});
  }
  return sightings;
}

std::vector<SensorFrame> WorldSim::Step() {
  const double previous_time = time_s();
  ++step_;
  const double dt = options_.step_s;

  // Robots move one after another against the others' latest poses, so two robots can never
  // step into each other in the same step.
  for (size_t i = 0; i < robots_.size(); ++i) {
    RobotState& state = robot_state_[i];
    const WheelCommand command = robots_[i].stationary ? WheelCommand{0.0, 0.0}
                                                       : state.autopilot.Command(state.last_scan);
    const double left_rotation = command.left_rad_s * dt;
    const double right_rotation = command.right_rad_s * dt;
    const double radius = options_.geometry.wheel_radius_m;
    const WheelSlip slip = DrawWheelSlip(options_.slip, state.slip_rng);
    const WheelTravel travel = slip.Travel(left_rotation, right_rotation, radius);
    const Pose2 candidate = IntegrateDiffDrive(true_poses_[i], travel.left_m, travel.right_m,
                                               options_.geometry.wheel_base_m);
    if (Collides(i, candidate)) {
      // The centre stays put but the body still yaws with the wheels' difference, pivoting on
      // the contact. Holding the heading too would deadlock two robots that meet side by side:
      // neither sees the other in its middle third, so neither would ever turn away.
      // Pushing against the obstacle stalls the wheels' common (forward) motion: the motor
      // controller's current limit holds them, so the wheels turn, and the encoders count,
      // only the difference. Wheels spinning freely on the spot would add phantom travel no
      // filter could explain; and the yaw comes from the wheels' real (stalled) turn: taken
      // from the unstalled candidate, the forward command's slip and scale asymmetry would
      // turn the robot by an amount its encoders never saw.
      ++state.blocked_steps;
      const double common_rotation = 0.5 * (left_rotation + right_rotation);
      const double left_turn = left_rotation - common_rotation;
      const double right_turn = right_rotation - common_rotation;
      const WheelTravel turn = slip.Travel(left_turn, right_turn, radius);
      true_poses_[i][kTheta] = IntegrateDiffDrive(true_poses_[i], turn.left_m, turn.right_m,
                                                  options_.geometry.wheel_base_m)[kTheta];
      state.encoder_left_rad += left_turn;
      state.encoder_right_rad += right_turn;
    } else {
      true_poses_[i] = candidate;
      state.encoder_left_rad += left_rotation;
      state.encoder_right_rad += right_rotation;
    }
  }

  const double period = options_.peer_fix.period_s;
  const bool peer_fix_due = options_.peer_fix.enabled &&
                            std::floor(time_s() / period) != std::floor(previous_time / period);
  std::vector<SensorFrame> frames;
  frames.reserve(robots_.size());
  for (size_t i = 0; i < robots_.size(); ++i) frames.push_back(Sense(i, peer_fix_due));
  return frames;
}

}  // namespace swarm::world
