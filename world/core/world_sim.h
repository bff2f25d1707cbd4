#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "common/geometry/diff_drive.h"
#include "world/core/arena.h"
#include "world/core/autopilot.h"
#include "world/core/grid_index.h"
#include "world/core/ray_cast.h"
#include "world/core/sensors.h"

namespace swarm::world {

struct RobotSpec {
  // Unique, >= 0; names the robot's random streams. Scenarios give ids >= 1 (their 0 means
  // "any robot"), so every id a scenario gives is valid here.
  int id;
  Pose2 start;  // world frame
  bool stationary = false;   // a surveyed beacon: never moves
  bool absolute_fix = true;  // receives the peer-fix proxy (when peer_fix.enabled)
};

struct WorldOptions {
  double step_s = 0.032;  // > 0; the paper's 32 ms
  DiffDriveGeometry geometry;
  double robot_radius_m = 0.25;  // > 0; robots are discs for collisions and for other LiDARs
  LidarOptions lidar;
  WheelSlipOptions slip;
  ImuOptions imu;
  PeerFixOptions peer_fix;
  PeerSensorOptions peer_sensor;
  AutopilotOptions autopilot;
  uint64_t seed = 1;  // the one experiment seed; the caller logs it
  // Threads that compute the robots' commands and sensors in a step (1 to 64; 1: the caller's
  // thread only; collisions are always resolved on the caller's thread, in spec order). Frames
  // and truth are bit-identical for every value: each robot draws only from its own streams.
  int threads = 1;
  // true: each robot's LiDAR, peer sensor and collision checks consider only the walls and
  // robots a uniform grid puts near it. false: every wall and every robot, the reference the
  // grid must equal bit for bit (tests and benchmarks compare the two).
  bool spatial_index = true;
};

// What one robot senses at one step. World frame for the IMU and the peer fix; the LiDAR layout
// is documented in sensors.h.
struct SensorFrame {
  int robot_id;
  int64_t step;    // 0 for the frame at the start poses
  double stamp_s;  // step * step_s
  // Cumulative wheel rotation [rad] since step 0, exact (like a wheel position sensor); the
  // increment over a step is the difference of consecutive frames. Zero at step 0.
  double encoder_left_rad;
  double encoder_right_rad;
  double imu_yaw_rad;  // [-pi, pi)
  std::vector<float> lidar_ranges_m;
  bool has_peer_fix;
  Eigen::Vector2d peer_fix_xy_m;  // zero when !has_peer_fix
  double peer_fix_sigma_m;        // per axis
  std::vector<PeerSighting> sightings;  // the other robots this robot sees at this step
};

// Returns "" when the options, arena and robots can run together, else one line naming the
// first bad field and a hint, e.g. "robots[1].start: ... (move the start pose)".
std::string ValidateWorldOptions(const WorldOptions& options, const Arena& arena,
                                 const std::vector<RobotSpec>& robots);

class ThreadPool;

// Ground truth and sensors of a robot swarm in a static arena, stepped at a fixed rate.
// Deterministic: the same arena, robots and options give bit-identical frames, whatever
// options.threads and options.spatial_index say.
class WorldSim {
 public:
  // Throws std::invalid_argument with ValidateWorldOptions' message when that is not empty.
  // Throws std::invalid_argument too when options.threads is outside [1, 64].
  WorldSim(Arena arena, std::vector<RobotSpec> robots, WorldOptions options);
  ~WorldSim();
  WorldSim(WorldSim&&) noexcept;

  // The step-0 frames: sensors at the start poses, zero encoders. One per robot, in spec order.
  const std::vector<SensorFrame>& initial_frames() const { return initial_frames_; }

  // Advances every robot by step_s and returns one frame per robot (spec order) sensed at the
  // new step. Each robot drives on its autopilot's command from its previous scan; a robot whose
  // new pose would come closer than robot_radius_m to a segment, or than 2 * robot_radius_m to
  // another robot, keeps its position with its forward motion stalled (the encoders count only
  // the turn); its heading follows the wheels' difference so it can turn away from the contact.
  std::vector<SensorFrame> Step();

  const std::vector<Pose2>& true_poses() const { return true_poses_; }
  const std::vector<RobotSpec>& robots() const { return robots_; }
  const Arena& arena() const { return arena_; }
  const WorldOptions& options() const { return options_; }
  int64_t step() const { return step_; }
  double time_s() const { return static_cast<double>(step_) * options_.step_s; }
  // Steps on which robot `index` (spec order) was held back by a collision.
  int64_t blocked_steps(size_t index) const { return robot_state_[index].blocked_steps; }

 private:
  struct RobotState {
    StochasticWanderer autopilot;
    std::mt19937_64 lidar_rng;
    std::mt19937_64 slip_rng;
    std::mt19937_64 imu_rng;
    std::mt19937_64 peer_fix_rng;
    std::mt19937_64 peer_sensor_rng;
    double encoder_left_rad = 0.0;
    double encoder_right_rad = 0.0;
    std::vector<float> last_scan;
    int64_t blocked_steps = 0;
  };
  // A robot's intended move in a step: computed from its own state only, so for all robots at
  // once; whether it happens depends on the others and is decided in spec order.
  struct Motion {
    double left_rotation_rad = 0.0;
    double right_rotation_rad = 0.0;
    WheelSlip slip;
    Pose2 candidate = Pose2::Zero();
  };
  // One per pool worker: what a robot's sensing needs besides its own state.
  struct SenseScratch {
    std::vector<int> near;             // indices from a grid query
    std::vector<int> near_robots;      // robots that may be within peer sensing range
    std::vector<Segment> segments;     // walls within sensing range
    std::vector<Disc> discs;           // other robots within LiDAR range
  };

  bool Collides(size_t index, const Pose2& candidate);
  SensorFrame Sense(size_t index, bool peer_fix_due, SenseScratch& scratch);
  std::vector<PeerSighting> SensePeers(size_t index, std::mt19937_64& rng,
                                       const SenseScratch& scratch) const;
  std::vector<SensorFrame> SenseAll(bool peer_fix_due);
  // Indices of the walls (segments_) that may lie within `radius_m` of `center`, ascending.
  void NearSegments(const Eigen::Vector2d& center, double radius_m, std::vector<int>* out) const;
  void IndexRobots(bool with_candidates);

  const Arena arena_;
  const std::vector<Segment> segments_;
  const std::vector<RobotSpec> robots_;
  const WorldOptions options_;
  std::vector<Pose2> true_poses_;
  std::vector<RobotState> robot_state_;
  std::vector<Motion> motions_;
  GridIndex segment_grid_;  // static: each wall's bounding box
  GridIndex robot_grid_;    // robot centres; rebuilt whenever they move
  std::vector<GridIndex::Item> robot_items_;
  std::vector<int> collision_near_;
  std::vector<SenseScratch> scratch_;  // one per pool worker
  std::unique_ptr<ThreadPool> pool_;
  std::vector<SensorFrame> initial_frames_;
  int64_t step_ = 0;
};

}  // namespace swarm::world
