#include "agent/comms/virtual_channel.h"

#include <algorithm>
#include <cmath>

namespace swarm::agent::comms {
namespace {

// SplitMix64: a counter-based generator, so the n-th draw of a stream needs no shared state
// and is the same on every platform (std distributions are not specified bit for bit).
uint64_t Mix(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

VirtualChannel::VirtualChannel(int receiver_id, CommsOptions options)
    : receiver_id_(receiver_id), options_(std::move(options)) {}

double VirtualChannel::Uniform(int sender, MessageKind kind, uint64_t index, uint64_t draw) const {
  uint64_t h = Mix(options_.seed);
  h = Mix(h ^ static_cast<uint64_t>(sender));
  h = Mix(h ^ (static_cast<uint64_t>(receiver_id_) << 20));
  h = Mix(h ^ (static_cast<uint64_t>(kind) << 40));
  h = Mix(h ^ index);
  h = Mix(h ^ draw);
  return static_cast<double>(h >> 11) * 0x1.0p-53;  // [0, 1)
}

bool VirtualChannel::Lost(const LinkFaults& faults, int sender, MessageKind kind, Stream& stream) {
  if (faults.loss <= 0.0) return false;
  if (faults.loss >= 1.0) return true;
  const double u = Uniform(sender, kind, stream.index, 0);
  if (faults.burst_length <= 1.0) return u < faults.loss;
  // Gilbert-Elliott with a lossless good state and a lossy bad state: leaving the bad state
  // with 1/B gives bursts of mean length B; entering it with p / (B (1 - p)) keeps the
  // long-run loss at p.
  const double leave_bad = 1.0 / faults.burst_length;
  const double enter_bad = std::min(1.0, faults.loss * leave_bad / (1.0 - faults.loss));
  stream.in_burst = stream.in_burst ? (u >= leave_bad) : (u < enter_bad);
  return stream.in_burst;
}

bool VirtualChannel::OverRate(const LinkFaults& faults, double stamp_s, Stream& stream) {
  if (faults.max_messages_per_s <= 0.0) return false;
  // A token bucket one second deep, refilled in sim time.
  const double depth = std::max(1.0, faults.max_messages_per_s);
  if (stream.tokens < 0.0) {
    stream.tokens = depth;
  } else {
    stream.tokens = std::min(depth, stream.tokens + (stamp_s - stream.last_stamp_s) *
                                                        faults.max_messages_per_s);
  }
  stream.last_stamp_s = stamp_s;
  if (stream.tokens < 1.0) return true;
  stream.tokens -= 1.0;
  return false;
}

Verdict VirtualChannel::Admit(int sender, MessageKind kind, double stamp_s) {
  LinkCounters& link = links_[sender];
  Stream& stream = streams_[{sender, static_cast<int>(kind)}];
  ++link.sent;
  const LinkFaults& faults = options_.For(sender, receiver_id_);
  // Every check runs (and draws) for every message, so one fault does not shift another's
  // random numbers.
  const bool cut = options_.Cut(sender, receiver_id_, stamp_s);
  const bool lost = Lost(faults, sender, kind, stream);
  const bool over_rate = OverRate(faults, stamp_s, stream);
  const double jitter =
      faults.jitter_s > 0.0 ? (2.0 * Uniform(sender, kind, stream.index, 1) - 1.0) * faults.jitter_s
                            : 0.0;
  ++stream.index;
  if (cut || lost || over_rate) {
    ++link.dropped;
    return {};
  }
  const double latency_s = std::max(0.0, faults.latency_s + jitter);
  if (latency_s > 0.0) ++link.delayed;
  return {true, stamp_s + latency_s};
}

LinkCounters VirtualChannel::Totals() const {
  LinkCounters total;
  for (const auto& [sender, link] : links_) {
    total.sent += link.sent;
    total.dropped += link.dropped;
    total.delayed += link.delayed;
    total.late_fused += link.late_fused;
    total.too_old += link.too_old;
  }
  return total;
}

}  // namespace swarm::agent::comms
