#pragma once

#include <array>
#include <cstdint>

#include "swarm_topics.h"

namespace swarm::agent {

// Why a sensor frame from a robot's drivers was refused (robot mode: nobody upstream keeps the
// stream in order, so the agent does).
enum class FrameRejection {
  kNone,
  kWrongRobot,  // robot_id is not ours
  kDuplicate,   // the step we already processed
  kOutOfOrder,  // older than the last processed step
  kNonFinite,   // stamp, encoders, IMU yaw or LiDAR geometry NaN/inf (a NaN encoder would
                // poison every later increment: they are differences of cumulative angles)
  kStampNotIncreasing,  // a newer step with a stamp not after the last one: clocks disagree
};
inline constexpr int kFrameRejectionCount = 6;
const char* FrameRejectionName(FrameRejection rejection);

// Accepts frames in strictly increasing step and stamp order, with finite scalars. A frame
// whose LiDAR ranges hold a NaN is accepted for odometry and IMU, but `scan_usable` is false:
// a NaN beam is a driver fault, not "no return" (+inf), and must not clear map cells.
class FrameScreen {
 public:
  explicit FrameScreen(int robot_id) : robot_id_(robot_id) {}

  struct Verdict {
    FrameRejection rejection = FrameRejection::kNone;
    bool scan_usable = true;
    bool accepted() const { return rejection == FrameRejection::kNone; }
  };
  // Accepting a frame makes it the new "last" frame.
  Verdict Check(const swarm_msg_SensorFrame& frame);

  int64_t rejected(FrameRejection rejection) const {
    return counts_[static_cast<int>(rejection)];
  }
  int64_t rejected_total() const;
  int64_t accepted() const { return counts_[static_cast<int>(FrameRejection::kNone)]; }
  int64_t unusable_scans() const { return unusable_scans_; }
  int64_t last_step() const { return last_step_; }

 private:
  int robot_id_;
  bool any_ = false;
  int64_t last_step_ = -1;
  double last_stamp_s_ = 0.0;
  std::array<int64_t, kFrameRejectionCount> counts_{};
  int64_t unusable_scans_ = 0;
};

}  // namespace swarm::agent
