#pragma once

#include <map>
#include <string>

#include "swarm_topics.h"

namespace swarm::monitor {

// The newest comms counters of every agent (they are cumulative), per incoming link.
class CommsLedger {
 public:
  void Add(const swarm_msg_CommsStats& stats);

  // Writes comms.csv (one row per link: receiver, sender, counters) and comms.json (the
  // totals over all links, as summary.json's "comms", plus the replay counts). "" or an error.
  std::string Write(const std::string& directory) const;

 private:
  struct Link {
    int64_t sent = 0, dropped = 0, delayed = 0, late_fused = 0, too_old = 0;
  };
  struct Agent {
    int64_t step = -1;
    int64_t replays = 0;
    int64_t replayed_steps = 0;
    std::map<int, Link> links;  // by sender
  };
  std::map<int, Agent> agents_;  // by receiver
};

}  // namespace swarm::monitor
