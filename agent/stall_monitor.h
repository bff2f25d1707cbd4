#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace swarm::agent {

// What a robot's agent does while its sensor stream is silent.
enum class StallPolicy {
  kPredict,  // dead reckoning from the last wheel rates, covariance growing (for at most
             // StallOptions::max_predict_s, then hold)
  kHold,     // keep the last filtered estimate (robots whose drivers stop the motors when
             // their sensors die)
};
std::optional<StallPolicy> ParseStallPolicy(std::string_view name);  // "predict" | "hold"
const char* StallPolicyName(StallPolicy policy);

struct StallOptions {
  // No frame for this long [s] is a stall. > the sensor period plus its jitter (32 ms frames:
  // 0.25 s is about eight missed frames).
  double stall_after_s = 0.25;
  StallPolicy policy = StallPolicy::kPredict;
  // Dead reckoning stops extrapolating after this long [s] (>= 0) and holds: unmeasured
  // motion is a guess that gets worse with every second.
  double max_predict_s = 5.0;
};

// A change of the stream's state, reported once per transition.
struct StallEvent {
  enum class Kind { kStalled, kResumed };
  Kind kind;
  // kStalled: the silence when the stall was declared (>= stall_after_s);
  // kResumed: the whole gap between the last frame before and the first frame after.
  double gap_s;
};

// What the estimate published at a given time rests on.
enum class EstimateBasis { kFiltered, kDeadReckoned, kHeld };

// Decides, from frame arrival times and the clock alone, whether the sensor stream is stalled
// and what the robot's published estimate should be. Times are seconds on one monotonic clock
// (the caller's), non-decreasing from call to call. Pure: no I/O, no clock of its own.
class StallMonitor {
 public:
  // `start_s`: when the agent began waiting; silence from then on counts like a gap.
  StallMonitor(const StallOptions& options, double start_s);

  // A frame was accepted at `now_s`. Returns kResumed when it ends a stall.
  std::optional<StallEvent> OnFrame(double now_s);
  // The loop's clock tick. Returns kStalled once, when the silence first exceeds the limit.
  std::optional<StallEvent> OnTick(double now_s);

  bool stalled() const { return stalled_; }
  double SinceLastFrame(double now_s) const { return now_s - last_frame_s_; }
  EstimateBasis Basis(double now_s) const;
  // How far [s] past the last frame the estimate at `now_s` should be extrapolated: the
  // silence, capped at max_predict_s, under kPredict while stalled; 0 otherwise.
  double PredictSpan(double now_s) const;

  int64_t stalls() const { return stalls_; }
  double longest_gap_s() const { return longest_gap_s_; }
  const StallOptions& options() const { return options_; }

 private:
  StallOptions options_;
  double last_frame_s_;
  bool stalled_ = false;
  int64_t stalls_ = 0;
  double longest_gap_s_ = 0.0;
};

}  // namespace swarm::agent
