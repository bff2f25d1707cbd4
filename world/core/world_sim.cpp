#include "world/core/world_sim.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "common/geometry/angle.h"
#include "world/core/random_streams.h"
#include "world/core/thread_pool.h"

namespace swarm::world {
namespace {

// Stream names are part of the reproducibility contract: renaming one changes its noise.
constexpr std::string_view kLidarStream = "lidar";
constexpr std::string_view kSlipStream = "wheel_slip";
constexpr std::string_view kImuStream = "imu";
constexpr std::string_view kPeerFixStream = "peer_fix";
constexpr std::string_view kPeerSensorStream = "peer_sensor";
constexpr std::string_view kAutopilotStream = "autopilot";

// Grid cell edge [m]: a few cells span a LiDAR's reach, few walls share a cell.
constexpr double kGridCell_m = 2.0;
// Grid queries reach this much beyond the exact distance a wall or robot must be within to
// matter, so rounding in the distance tests can only add candidates, never drop one.
constexpr double kIndexSlack_m = 1e-3;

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
      options_(std::move(options)),
      segment_grid_(arena_.half_extent_m, kGridCell_m),
      robot_grid_(arena_.half_extent_m, kGridCell_m) {
  const std::string error = ValidateWorldOptions(options_, arena_, robots_);
  if (!error.empty()) throw std::invalid_argument(error);
  pool_ = std::make_unique<ThreadPool>(options_.threads);
  scratch_.resize(static_cast<size_t>(pool_->threads()));

  std::vector<GridIndex::Item> walls;
  walls.reserve(segments_.size());
  for (size_t s = 0; s < segments_.size(); ++s) {
    const Segment& segment = segments_[s];
    walls.push_back({static_cast<int>(s), segment.a.cwiseMin(segment.b),
                     segment.a.cwiseMax(segment.b)});
  }
  segment_grid_.Build(walls);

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
  motions_.resize(robots_.size());
  initial_frames_ = SenseAll(false);
}

WorldSim::~WorldSim() = default;
WorldSim::WorldSim(WorldSim&&) noexcept = default;

void WorldSim::NearSegments(const Eigen::Vector2d& center, double radius_m,
                            std::vector<int>* out) const {
  if (!options_.spatial_index) {
    out->resize(segments_.size());
    for (size_t s = 0; s < segments_.size(); ++s) (*out)[s] = static_cast<int>(s);
    return;
  }
  const Eigen::Vector2d reach = Eigen::Vector2d::Constant(radius_m + kIndexSlack_m);
  segment_grid_.Query(center - reach, center + reach, out);
}

// The robot grid holds every robot's pose; with_candidates adds each robot's intended move
// too, so that during the motion phase, when each robot is at one of the two, a query finds it
// wherever it is.
void WorldSim::IndexRobots(bool with_candidates) {
  if (!options_.spatial_index) return;
  robot_items_.clear();
  for (size_t i = 0; i < true_poses_.size(); ++i) {
    const Eigen::Vector2d at = true_poses_[i].head<2>();
    robot_items_.push_back({static_cast<int>(i), at, at});
    if (with_candidates) {
      const Eigen::Vector2d to = motions_[i].candidate.head<2>();
      robot_items_.push_back({static_cast<int>(i), to, to});
    }
  }
  robot_grid_.Build(robot_items_);
}

bool WorldSim::Collides(size_t index, const Pose2& candidate) {
  const Eigen::Vector2d position = candidate.head<2>();
  const double radius = options_.robot_radius_m;
  NearSegments(position, radius, &collision_near_);
  for (const int s : collision_near_) {
    if (DistanceToSegment(position, segments_[static_cast<size_t>(s)]) < radius) return true;
  }
  const auto overlaps = [&](size_t other) {
    return other != index &&
           (true_poses_[other].head<2>() - position).squaredNorm() < 4.0 * radius * radius;
  };
  if (!options_.spatial_index) {
    for (size_t other = 0; other < true_poses_.size(); ++other) {
      if (overlaps(other)) return true;
    }
    return false;
  }
  const Eigen::Vector2d reach = Eigen::Vector2d::Constant(2.0 * radius + kIndexSlack_m);
  robot_grid_.Query(position - reach, position + reach, &collision_near_);
  for (const int other : collision_near_) {
    if (overlaps(static_cast<size_t>(other))) return true;
  }
  return false;
}

// Touches only robot `index`'s state and `scratch` (one call per robot per step), so the pool
// may sense robots in any order on any thread.
SensorFrame WorldSim::Sense(size_t index, bool peer_fix_due, SenseScratch& scratch) {
  RobotState& state = robot_state_[index];
  const Pose2& pose = true_poses_[index];
  const Eigen::Vector2d position = pose.head<2>();
  const double radius = options_.robot_radius_m;

  // Walls and robots out of reach cannot change a beam or a sighting: a beam only returns
  // within max_range_m, a peer only counts within range_m (and a wall hiding it lies closer).
  const double lidar_reach = options_.lidar.max_range_m;
  const double peer_reach = options_.peer_sensor.enabled ? options_.peer_sensor.range_m : 0.0;
  NearSegments(position, std::max(lidar_reach, peer_reach), &scratch.near);
  scratch.segments.clear();
  for (const int s : scratch.near) scratch.segments.push_back(segments_[static_cast<size_t>(s)]);

  scratch.discs.clear();
  scratch.near_robots.clear();
  const auto add_robot = [&](size_t other) {
    if (other == index) return;
    const double distance = (true_poses_[other].head<2>() - position).norm();
    if (!options_.spatial_index || distance <= lidar_reach + radius + kIndexSlack_m) {
      scratch.discs.push_back({true_poses_[other].head<2>(), radius});
    }
    if (!options_.spatial_index || distance <= peer_reach + kIndexSlack_m) {
      scratch.near_robots.push_back(static_cast<int>(other));
    }
  };
  if (options_.spatial_index) {
    const Eigen::Vector2d reach =
        Eigen::Vector2d::Constant(std::max(lidar_reach + radius, peer_reach) + kIndexSlack_m);
    robot_grid_.Query(position - reach, position + reach, &scratch.near);
    for (const int other : scratch.near) add_robot(static_cast<size_t>(other));
  } else {
    for (size_t other = 0; other < true_poses_.size(); ++other) add_robot(other);
  }

  SensorFrame frame;
  frame.robot_id = robots_[index].id;
  frame.step = step_;
  frame.stamp_s = time_s();
  frame.encoder_left_rad = state.encoder_left_rad;
  frame.encoder_right_rad = state.encoder_right_rad;
  frame.imu_yaw_rad = SimulateImuYaw(pose[kTheta], options_.imu, state.imu_rng);
  frame.lidar_ranges_m =
      SimulateLidar(scratch.segments, scratch.discs, pose, options_.lidar, state.lidar_rng);
  peer_fix_due = peer_fix_due && robots_[index].absolute_fix;
  frame.has_peer_fix = peer_fix_due;
  frame.peer_fix_xy_m = peer_fix_due ? SimulatePeerFix(pose, options_.peer_fix, state.peer_fix_rng)
                                     : Eigen::Vector2d::Zero();
  frame.peer_fix_sigma_m = options_.peer_fix.sigma_m;
  if (options_.peer_sensor.enabled) {
    frame.sightings = SensePeers(index, state.peer_sensor_rng, scratch);
  }
  state.last_scan = frame.lidar_ranges_m;
  return frame;
}

std::vector<PeerSighting> WorldSim::SensePeers(size_t index, std::mt19937_64& rng,
                                               const SenseScratch& scratch) const {
  const PeerSensorOptions& sensor = options_.peer_sensor;
  const Pose2& me = true_poses_[index];
  std::normal_distribution<double> range_noise(0.0, sensor.range_sigma_m);
  std::normal_distribution<double> bearing_noise(0.0, sensor.bearing_sigma_rad);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<PeerSighting> sightings;
  auto near = scratch.near_robots.begin();  // ascending, a superset of the robots in range
  for (size_t other = 0; other < true_poses_.size(); ++other) {
    if (other == index) continue;
    // Every candidate draws the same numbers whether seen or not, so one robot's visibility
    // does not shift another's noise. The draws are the only per-pair work left for robots
    // out of range: the geometry runs for the near ones only.
    const double range_draw = range_noise(rng);
    const double bearing_draw = bearing_noise(rng);
    const double detection_draw = uniform(rng);
    if (near == scratch.near_robots.end() || static_cast<size_t>(*near) != other) continue;
    ++near;
    const Eigen::Vector2d delta = true_poses_[other].head<2>() - me.head<2>();
    const double range = delta.norm();
    const double bearing = WrapAngle(std::atan2(delta.y(), delta.x()) - me[kTheta]);
    if (range > sensor.range_m || std::abs(bearing) > 0.5 * sensor.fov_rad) continue;
    if (detection_draw >= sensor.detection_probability) continue;
    if (!LineOfSight(scratch.segments, me.head<2>(), true_poses_[other].head<2>())) continue;
    sightings.push_back({robots_[other].id, std::max(0.0, range + range_draw),
                         WrapAngle(bearing + bearing_draw)});
  }
  return sightings;
}

std::vector<SensorFrame> WorldSim::SenseAll(bool peer_fix_due) {
  IndexRobots(/*with_candidates=*/false);
  std::vector<SensorFrame> frames(robots_.size());
  pool_->ParallelFor(robots_.size(), [&](size_t i, int worker) {
    frames[i] = Sense(i, peer_fix_due, scratch_[static_cast<size_t>(worker)]);
  });
  return frames;
}

std::vector<SensorFrame> WorldSim::Step() {
  const double previous_time = time_s();
  ++step_;
  const double dt = options_.step_s;
  const double radius = options_.geometry.wheel_radius_m;

  // Each robot's command and slip come from its own scan and streams: all robots at once.
  pool_->ParallelFor(robots_.size(), [&](size_t i, int) {
    RobotState& state = robot_state_[i];
    Motion& motion = motions_[i];
    const WheelCommand command = robots_[i].stationary ? WheelCommand{0.0, 0.0}
                                                       : state.autopilot.Command(state.last_scan);
    motion.left_rotation_rad = command.left_rad_s * dt;
    motion.right_rotation_rad = command.right_rad_s * dt;
    motion.slip = DrawWheelSlip(options_.slip, state.slip_rng);
    const WheelTravel travel =
        motion.slip.Travel(motion.left_rotation_rad, motion.right_rotation_rad, radius);
    motion.candidate = IntegrateDiffDrive(true_poses_[i], travel.left_m, travel.right_m,
                                          options_.geometry.wheel_base_m);
  });
  IndexRobots(/*with_candidates=*/true);

  // Robots move one after another against the others' latest poses, so two robots can never
  // step into each other in the same step.
  for (size_t i = 0; i < robots_.size(); ++i) {
    RobotState& state = robot_state_[i];
    const Motion& motion = motions_[i];
    const double left_rotation = motion.left_rotation_rad;
    const double right_rotation = motion.right_rotation_rad;
    if (Collides(i, motion.candidate)) {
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
      const WheelTravel turn = motion.slip.Travel(left_turn, right_turn, radius);
      true_poses_[i][kTheta] = IntegrateDiffDrive(true_poses_[i], turn.left_m, turn.right_m,
                                                  options_.geometry.wheel_base_m)[kTheta];
      state.encoder_left_rad += left_turn;
      state.encoder_right_rad += right_turn;
    } else {
      true_poses_[i] = motion.candidate;
      state.encoder_left_rad += left_rotation;
      state.encoder_right_rad += right_rotation;
    }
  }

  const double period = options_.peer_fix.period_s;
  const bool peer_fix_due = options_.peer_fix.enabled &&
                            std::floor(time_s() / period) != std::floor(previous_time / period);
  return SenseAll(peer_fix_due);
}

}  // namespace swarm::world
