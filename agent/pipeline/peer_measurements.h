#pragma once

#include <cstdint>
#include <vector>

#include "agent/core/estimation/range_bearing.h"

namespace swarm::agent {

// One peer measurement as the pipeline receives it: who it involves and which side we are on.
struct PeerItem {
  int peer_id = 0;
  bool we_are_target = true;  // true: the peer saw us; false: we saw the peer
  estimation::PeerSightingInput sighting;
};

// The peer measurements taken at one step (their stamp), whenever they arrive.
struct PeerGroup {
  int64_t step = 0;
  std::vector<PeerItem> items;
};

}  // namespace swarm::agent
