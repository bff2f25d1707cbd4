#include "agent/frame_screen.h"

#include <cmath>

namespace swarm::agent {

const char* FrameRejectionName(FrameRejection rejection) {
  switch (rejection) {
    case FrameRejection::kNone: return "accepted";
    case FrameRejection::kWrongRobot: return "wrong robot";
    case FrameRejection::kDuplicate: return "duplicate";
    case FrameRejection::kOutOfOrder: return "out of order";
    case FrameRejection::kNonFinite: return "non-finite";
    case FrameRejection::kStampNotIncreasing: return "stamp not increasing";
  }
  return "?";
}

int64_t FrameScreen::rejected_total() const {
  int64_t total = 0;
  for (int i = 1; i < kFrameRejectionCount; ++i) total += counts_[i];
  return total;
}

FrameScreen::Verdict FrameScreen::Check(const swarm_msg_SensorFrame& frame) {
  Verdict verdict;
  if (frame.robot_id != robot_id_) {
    verdict.rejection = FrameRejection::kWrongRobot;
  } else if (any_ && frame.step == last_step_) {
    verdict.rejection = FrameRejection::kDuplicate;
  } else if (any_ && frame.step < last_step_) {
    verdict.rejection = FrameRejection::kOutOfOrder;
  } else if (!std::isfinite(frame.stamp_s) || !std::isfinite(frame.encoder_left_rad) ||
             !std::isfinite(frame.encoder_right_rad) || !std::isfinite(frame.imu_yaw_rad) ||
             !std::isfinite(frame.lidar_angle_min_rad) ||
             !std::isfinite(frame.lidar_angle_increment_rad)) {
    verdict.rejection = FrameRejection::kNonFinite;
  } else if (any_ && frame.stamp_s <= last_stamp_s_) {
    verdict.rejection = FrameRejection::kStampNotIncreasing;
  }
  ++counts_[static_cast<int>(verdict.rejection)];
  if (!verdict.accepted()) return verdict;

  for (uint32_t i = 0; i < frame.lidar_ranges_m._length; ++i) {
    if (std::isnan(frame.lidar_ranges_m._buffer[i])) {
      verdict.scan_usable = false;
      ++unusable_scans_;
      break;
    }
  }
  any_ = true;
  last_step_ = frame.step;
  last_stamp_s_ = frame.stamp_s;
  return verdict;
}

}  // namespace swarm::agent
