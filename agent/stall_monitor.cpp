#include "agent/stall_monitor.h"

#include <algorithm>

namespace swarm::agent {

std::optional<StallPolicy> ParseStallPolicy(std::string_view name) {
  if (name == "predict") return StallPolicy::kPredict;
  if (name == "hold") return StallPolicy::kHold;
  return std::nullopt;
}

const char* StallPolicyName(StallPolicy policy) {
  return policy == StallPolicy::kPredict ? "predict" : "hold";
}

StallMonitor::StallMonitor(const StallOptions& options, double start_s)
    : options_(options), last_frame_s_(start_s) {}

std::optional<StallEvent> StallMonitor::OnFrame(double now_s) {
  const double gap_s = now_s - last_frame_s_;
  longest_gap_s_ = std::max(longest_gap_s_, gap_s);
  last_frame_s_ = now_s;
  // A frame that arrives late but before any tick noticed is still a stall: the estimate was
  // stale that long whether or not anyone looked.
  const bool was_stalled = stalled_ || gap_s > options_.stall_after_s;
  if (!stalled_ && was_stalled) ++stalls_;
  stalled_ = false;
  if (!was_stalled) return std::nullopt;
  return StallEvent{StallEvent::Kind::kResumed, gap_s};
}

std::optional<StallEvent> StallMonitor::OnTick(double now_s) {
  const double silence_s = now_s - last_frame_s_;
  if (stalled_ || silence_s <= options_.stall_after_s) return std::nullopt;
  stalled_ = true;
  ++stalls_;
  return StallEvent{StallEvent::Kind::kStalled, silence_s};
}

EstimateBasis StallMonitor::Basis(double now_s) const {
  if (!stalled_) return EstimateBasis::kFiltered;
  if (options_.policy == StallPolicy::kHold) return EstimateBasis::kHeld;
  return SinceLastFrame(now_s) <= options_.max_predict_s ? EstimateBasis::kDeadReckoned
                                                         : EstimateBasis::kHeld;
}

double StallMonitor::PredictSpan(double now_s) const {
  if (!stalled_ || options_.policy != StallPolicy::kPredict) return 0.0;
  return std::clamp(SinceLastFrame(now_s), 0.0, options_.max_predict_s);
}

}  // namespace swarm::agent
