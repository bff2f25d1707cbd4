#pragma once

#include <optional>
#include <string_view>

namespace swarm {

// How a trial estimates the robots' poses: the paper's three test cases, the consistent variant
// of the greedy one, and the centralized reference. One enum for the launcher, the scenario
// loader, the agents and the centralized process; the scenario files spell a mode as a string
// (ParseMode).
enum class Mode {
  kOdometry,     // dead reckoning from the wheel encoders only
  kImu,          // EKF: odometry prediction + IMU heading update every step
  kGreedyNaive,  // kImu plus every peer measurement available at the step, in one stacked
                 // correction, peers' estimates taken as independent of ours (the paper's)
  kGreedyCi,     // the same measurements, each fused by covariance intersection: consistent
                 // when the peer's estimate already holds our own information
  kCentralized,  // one joint EKF over every robot (a process of its own, not an agent)
};

// Accepts the names ModeName gives and "greedy" (the paper's name for kGreedyNaive);
// std::nullopt for anything else.
std::optional<Mode> ParseMode(std::string_view name);
// The canonical name ("greedy-naive" for kGreedyNaive).
const char* ModeName(Mode mode);
// Every name ParseMode accepts, comma separated, for error messages.
const char* KnownModeNames();

// The modes that fuse peer measurements (and so exchange them).
constexpr bool IsGreedy(Mode mode) { return mode == Mode::kGreedyNaive || mode == Mode::kGreedyCi; }
// The modes an agent process runs (every mode but the centralized reference).
constexpr bool IsAgentMode(Mode mode) { return mode != Mode::kCentralized; }

}  // namespace swarm
