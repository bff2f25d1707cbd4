#include "agent/comms/link_faults.h"

#include <algorithm>

namespace swarm::agent::comms {
namespace {

bool Contains(const std::vector<int>& ids, int id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

bool InWindow(double stamp_s, double start_s, double end_s) {
  return stamp_s >= start_s && stamp_s < end_s;
}

}  // namespace

const LinkFaults& CommsOptions::For(int sender, int receiver) const {
  for (const LinkOverride& link : overrides) {
    if ((link.sender == 0 || link.sender == sender) &&
        (link.receiver == 0 || link.receiver == receiver)) {
      return link.faults;
    }
  }
  return faults;
}

bool CommsOptions::Cut(int sender, int receiver, double stamp_s) const {
  for (const Dropout& dropout : dropouts) {
    if (dropout.robot == sender && InWindow(stamp_s, dropout.start_s, dropout.end_s)) return true;
  }
  for (const Partition& partition : partitions) {
    if (!InWindow(stamp_s, partition.start_s, partition.end_s)) continue;
    const auto in_b = [&](int id) {
      return partition.group_b.empty() ? !Contains(partition.group_a, id)
                                       : Contains(partition.group_b, id);
    };
    const bool a_to_b = Contains(partition.group_a, sender) && in_b(receiver);
    const bool b_to_a = Contains(partition.group_a, receiver) && in_b(sender);
    if (a_to_b || b_to_a) return true;
  }
  return false;
}

}  // namespace swarm::agent::comms
