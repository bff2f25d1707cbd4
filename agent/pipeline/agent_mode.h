#pragma once

#include <optional>
#include <string>

namespace swarm::agent {

// The paper's three test cases, as agent modes.
enum class AgentMode {
  kOdometry,  // dead reckoning from the wheel encoders only
  kImu,       // EKF: odometry prediction + the robot's own absolute sensors (IMU heading,
              // surveyed landmarks) every step; "imu" and "landmarks" name it
  kGreedyNaive,  // kImu plus every peer measurement available at the step, in one stacked
                 // correction, peers' estimates taken as independent of ours (the paper's)
  kGreedyCi,     // the same measurements, each fused by covariance intersection: consistent
                 // when the peer's estimate already holds our own information
};

std::optional<AgentMode> ParseAgentMode(const std::string& name);
const char* AgentModeName(AgentMode mode);

}  // namespace swarm::agent
