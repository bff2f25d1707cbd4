#pragma once

#include <cstdint>
#include <map>
#include <utility>

#include "agent/comms/link_faults.h"

namespace swarm::agent::comms {

// The two kinds of peer message an agent listens to; each has its own loss chain and rate
// budget per link, so a message's fate does not depend on how DDS interleaves the topics.
enum class MessageKind { kEstimate = 0, kDetection = 1 };

struct LinkCounters {
  int64_t sent = 0;        // messages the sender put on this link (all reach us over DDS)
  int64_t dropped = 0;     // lost: random loss, burst, partition, dropout or rate cap
  int64_t delayed = 0;     // delivered with a latency > 0
  int64_t late_fused = 0;  // measurements that missed their step and were fused anyway
  int64_t too_old = 0;     // measurements that missed their step and were thrown away
};

struct Verdict {
  bool delivered = false;
  double release_s = 0.0;  // the receiver may use the message from this (sim) time on
};

// The receiving end of every link to one agent: decides, deterministically from the seed,
// the link and the message's place in its stream, whether a message is lost and when it
// arrives. The fault model lives here rather than in the network so that a run is repeatable
// and every drop and delay is counted per link.
class VirtualChannel {
 public:
  VirtualChannel(int receiver_id, CommsOptions options);

  // A message of `kind` from `sender`, stamped `stamp_s` (sim time). Messages of one kind
  // from one sender must come in stamp order (DDS keeps a writer's order).
  Verdict Admit(int sender, MessageKind kind, double stamp_s);

  void CountLateFused(int sender) { ++links_[sender].late_fused; }
  void CountTooOld(int sender) { ++links_[sender].too_old; }

  const std::map<int, LinkCounters>& links() const { return links_; }  // by sender
  LinkCounters Totals() const;

 private:
  struct Stream {  // one (sender, kind)
    uint64_t index = 0;          // messages seen: the position that picks the random numbers
    bool in_burst = false;       // Gilbert-Elliott state
    double tokens = -1.0;        // rate cap bucket; < 0: not started
    double last_stamp_s = 0.0;
  };
  double Uniform(int sender, MessageKind kind, uint64_t index, uint64_t draw) const;
  bool Lost(const LinkFaults& faults, int sender, MessageKind kind, Stream& stream);
  bool OverRate(const LinkFaults& faults, double stamp_s, Stream& stream);

  const int receiver_id_;
  const CommsOptions options_;
  std::map<std::pair<int, int>, Stream> streams_;  // (sender, kind)
  std::map<int, LinkCounters> links_;
};

}  // namespace swarm::agent::comms
