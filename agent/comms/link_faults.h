#pragma once

#include <cstdint>
#include <vector>

namespace swarm::agent::comms {

// What one link (sender -> receiver) does to the messages on it. Plain values: the scenario's
// comms block is turned into these by agent/scenario_options.
struct LinkFaults {
  double loss = 0.0;              // long-run fraction lost
  double burst_length = 1.0;      // mean loss burst in messages; <= 1: independent losses
  double latency_s = 0.0;
  double jitter_s = 0.0;          // uniform in [-jitter, +jitter], latency floored at 0
  double max_messages_per_s = 0;  // per link and topic; 0: no cap; excess is dropped
};

struct LinkOverride {
  int sender = 0;                 // 0: any
  int receiver = 0;               // 0: any
  LinkFaults faults;
};

// Links between group_a and group_b are cut, both ways, for start_s <= stamp < end_s.
struct Partition {
  double start_s = 0.0;
  double end_s = 0.0;
  std::vector<int> group_a;
  std::vector<int> group_b;       // empty: everybody not in group_a
};

// Nobody hears `robot` for start_s <= stamp < end_s.
struct Dropout {
  int robot = 0;
  double start_s = 0.0;
  double end_s = 0.0;
};

struct CommsOptions {
  LinkFaults faults;              // every link unless an override matches
  std::vector<LinkOverride> overrides;
  std::vector<Partition> partitions;
  std::vector<Dropout> dropouts;
  uint64_t seed = 1;

  // The faults of the link sender -> receiver: the first matching override, else `faults`.
  const LinkFaults& For(int sender, int receiver) const;
  bool Cut(int sender, int receiver, double stamp_s) const;  // partition or dropout
};

}  // namespace swarm::agent::comms
