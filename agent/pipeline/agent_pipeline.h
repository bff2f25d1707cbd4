#pragma once

#include <Eigen/Core>
#include <deque>
#include <map>
#include <optional>
#include <vector>

#include "agent/core/estimation/motion_model.h"
#include "agent/core/estimation/pose_ekf.h"
#include "agent/core/estimation/range_bearing.h"
#include "agent/core/mapping/laser_scan.h"
#include "agent/core/mapping/scan_mapper.h"
#include "agent/pipeline/peer_measurements.h"
#include "common/config/mode.h"
#include "common/geometry/diff_drive.h"

namespace swarm::agent {

// A surveyed landmark our camera saw: (range [m], bearing [rad]) in our frame.
struct LandmarkReading {
  int landmark_id = 0;
  Eigen::Vector2d range_bearing = Eigen::Vector2d::Zero();
};

// A landmark of the robots' map: its surveyed position and the survey's covariance.
struct KnownLandmark {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // symmetric, >= 0
};

// Everything one step of one robot brings in. The agent does not know whether it comes from
// the world process, a log or a robot's drivers.
struct StepInput {
  int64_t step = 0;
  double stamp_s = 0.0;
  estimation::WheelOdometry odometry{0.0, 0.0};  // encoder increments since the last step
  // A robot that reports body velocities instead of encoders: replaces `odometry` when set
  // (dt_s 0, a first frame, predicts nothing).
  std::optional<estimation::VelocityOdometry> velocity;
  double imu_yaw_rad = 0.0;                      // world-frame heading
  bool has_imu = true;                           // false: imu_yaw_rad is no reading
  std::vector<LandmarkReading> landmarks;        // surveyed landmarks seen at this step
  mapping::LaserScan scan;
  std::optional<Eigen::Vector2d> peer_fix_xy_m;  // the paper's proxy fix, world frame
  double peer_fix_sigma_m = 0.0;
  std::vector<Eigen::Vector2d> peer_positions_m; // latest estimates of the other robots
  // Peer measurements that reached us since the last step, by stamp. Those of the previous
  // step are on time: the state is still at their stamp. Older ones are late (see LatePolicy).
  std::vector<PeerGroup> peer_groups;
};

// What to do with a peer measurement that arrives after the step it was taken at.
enum class LatePolicy {
  kReplay,     // rewind to its stamp, fuse it there, re-apply every step since
  kAsCurrent,  // fuse it now, as if taken now (cheap, wrong by the motion since its stamp)
  kDrop,       // throw it away
};

struct PipelineOptions {
  Mode mode = Mode::kGreedyNaive;  // an agent mode (IsAgentMode)
  double step_s = 0.032;
  DiffDriveGeometry geometry;
  estimation::MotionNoiseOptions motion_noise;
  estimation::VelocityNoiseOptions velocity_noise;  // for StepInput::velocity
  // The map our camera's landmark readings refer to, by id, and the camera's R for them,
  // diag(range^2, bearing^2). A reading of a landmark not in it is refused, counted.
  std::map<int, KnownLandmark> landmarks;
  Eigen::Matrix2d landmark_sensor_covariance = Eigen::Matrix2d::Identity() * 1e-4;
  // > 0: the EKF carries states for the wheels' scale errors with this prior (1 sigma,
  // fraction of travel), considered or estimated, and motion_noise.scale_sigma should be 0.
  // 0: none.
  double wheel_scale_sigma = 0.0;
  estimation::WheelScaleStates wheel_scale_states = estimation::WheelScaleStates::kConsider;
  double imu_sigma_rad = 0.02;
  double gate_probability = 0.99;
  estimation::CiOptions ci;  // how greedy-ci weighs the peer measurements
  mapping::OccupancyGridOptions grid;
  mapping::ScanMapperOptions mapper;
  LatePolicy late_policy = LatePolicy::kReplay;
  int history_steps = 63;  // how far back a late measurement can still be fused (2 s)
};

struct StepTotals {
  int64_t peer_fused = 0;
  int64_t peer_gated = 0;
  int64_t fused = 0;
  int64_t gated = 0;
  int64_t rejected = 0;
  int64_t scans_inserted = 0;
  int64_t scans_skipped_turning = 0;
  int64_t replays = 0;          // rewinds for late measurements
  int64_t replayed_steps = 0;   // steps re-applied by them
};

// The fate of each late peer measurement of one step, for the comms counters.
struct LateFate {
  int peer_id = 0;
  bool fused = false;  // false: too old for the history (or the policy drops late ones)
};

// One agent's estimation and mapping, step by step: predict from the odometry (wheel
// encoders or body velocities), then one greedy correction with every measurement the step
// brought, then map with the new estimate. The robot's own absolute sensors (IMU heading,
// surveyed landmarks, the proxy fix) are fused as independent measurements in every mode but
// odometry; peers' measurements in the greedy modes.
class AgentPipeline {
 public:
  AgentPipeline(const PipelineOptions& options, const Pose2& start_pose,
                const Eigen::Matrix3d& start_covariance);

  // Returns what became of the late peer measurements in `input` (on-time ones are not listed).
  std::vector<LateFate> Process(const StepInput& input);

  const Pose2& pose() const { return ekf_.state(); }
  const Eigen::Matrix3d& covariance() const { return ekf_.covariance(); }
  estimation::AugmentedCovariance augmented_covariance() const {
    return ekf_.augmented_covariance();
  }
  const Eigen::Vector2d& wheel_scale() const { return ekf_.wheel_scale(); }
  const StepTotals& totals() const { return totals_; }
  const mapping::OccupancyGrid& grid() const { return mapper_.grid(); }

 private:
  // One processed step, kept so a late measurement can be fused at its stamp and the steps
  // after it re-applied.
  // The robot's own readings of one step: what OwnStep fuses (and a replay re-applies).
  struct OwnReadings {
    estimation::WheelOdometry odometry{0.0, 0.0};
    std::optional<estimation::VelocityOdometry> velocity;
    std::optional<double> imu_yaw_rad;
    std::optional<Eigen::Vector2d> peer_fix_xy_m;
    double peer_fix_sigma_m = 0.0;
    std::vector<LandmarkReading> landmarks;
  };
  static OwnReadings OwnReadingsOf(const StepInput& input);

  struct HistoryEntry {
    int64_t step = 0;
    Pose2 pose;                    // after this step's own corrections, before its peer items
    estimation::AugmentedCovariance covariance;  // all of it, the wheel-scale states' part too
    Eigen::Vector2d wheel_scale = Eigen::Vector2d::Zero();  // their estimate, if any
    OwnReadings own;
    std::vector<PeerItem> peer_items;  // every peer measurement stamped at this step
    estimation::CorrectionReport peer_counted;  // what of them the totals already hold
  };

  // Predict from the odometry, then correct with IMU heading, landmarks and proxy fix.
  estimation::CorrectionReport OwnStep(const OwnReadings& own);
  estimation::CorrectionReport FusePeerItems(const std::vector<PeerItem>& items);
  // Fuses `entry`'s peer items onto the current state; counts only what is new.
  void FuseEntry(HistoryEntry& entry);
  void Replay(size_t from_index);
  // What a replay restores: the filter's state and whole covariance after this step.
  void SaveFilterState(HistoryEntry* entry) const;
  std::optional<size_t> Find(int64_t step) const;  // index into history_
  void Count(const estimation::CorrectionReport& report, bool peer);

  const PipelineOptions options_;
  estimation::PoseEkf ekf_;
  mapping::ScanMapper mapper_;
  StepTotals totals_;
  std::deque<HistoryEntry> history_;
  std::vector<estimation::Measurement> measurements_;  // reused each step
};

}  // namespace swarm::agent
