#include "common/config/mode.h"

namespace swarm {

std::optional<Mode> ParseMode(std::string_view name) {
  if (name == "odometry") return Mode::kOdometry;
  // The robot's own absolute sensors only: the IMU where the robot has one (simulation), the
  // surveyed landmarks where it has those (a replayed dataset); both where both.
  if (name == "imu" || name == "landmarks") return Mode::kImu;
  if (name == "greedy" || name == "greedy-naive") return Mode::kGreedyNaive;
  if (name == "greedy-ci") return Mode::kGreedyCi;
  if (name == "centralized") return Mode::kCentralized;
  return std::nullopt;
}

const char* ModeName(Mode mode) {
  switch (mode) {
    case Mode::kOdometry: return "odometry";
    case Mode::kImu: return "imu";
    case Mode::kGreedyNaive: return "greedy-naive";
    case Mode::kGreedyCi: return "greedy-ci";
    case Mode::kCentralized: return "centralized";
  }
  return "unknown";
}

const char* KnownModeNames() {
  return "odometry, imu, landmarks, greedy, greedy-naive, greedy-ci, centralized";
}

}  // namespace swarm
