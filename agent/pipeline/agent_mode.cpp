#include "agent/pipeline/agent_mode.h"

namespace swarm::agent {

std::optional<AgentMode> ParseAgentMode(const std::string& name) {
  if (name == "odometry") return AgentMode::kOdometry;
  // The robot's own absolute sensors only: the IMU where the robot has one (simulation), the
  // surveyed landmarks where it has those (a replayed dataset); both where both.
  if (name == "imu" || name == "landmarks") return AgentMode::kImu;
  // "greedy" is the paper's name: fuse everything, independence assumed.
  if (name == "greedy" || name == "greedy-naive") return AgentMode::kGreedyNaive;
  if (name == "greedy-ci") return AgentMode::kGreedyCi;
  return std::nullopt;
}

const char* AgentModeName(AgentMode mode) {
  switch (mode) {
    case AgentMode::kOdometry:
      return "odometry";
    case AgentMode::kImu:
      return "imu";
    case AgentMode::kGreedyNaive:
      return "greedy-naive";
    case AgentMode::kGreedyCi:
      return "greedy-ci";
  }
  return "unknown";
}

}  // namespace swarm::agent
