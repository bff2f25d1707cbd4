#include "monitor/comms_ledger.h"

#include <fstream>
#include <nlohmann/json.hpp>

namespace swarm::monitor {

void CommsLedger::Add(const swarm_msg_CommsStats& stats) {
  Agent& agent = agents_[stats.robot_id];
  if (stats.step < agent.step) return;  // counters only grow: an older sample says less
  agent.step = stats.step;
  agent.replays = stats.replays;
  agent.replayed_steps = stats.replayed_steps;
  agent.links.clear();
  for (uint32_t i = 0; i < stats.links._length; ++i) {
    const swarm_msg_CommsLink& link = stats.links._buffer[i];
    agent.links[link.sender_id] = {link.sent, link.dropped, link.delayed, link.late_fused,
                                   link.too_old};
  }
}

std::string CommsLedger::Write(const std::string& directory) const {
  Link total;
  int64_t replays = 0, replayed_steps = 0;
  std::ofstream csv(directory + "/comms.csv");
  csv << "receiver,sender,sent,dropped,delayed,late_fused,too_old\n";
  for (const auto& [receiver, agent] : agents_) {
    replays += agent.replays;
    replayed_steps += agent.replayed_steps;
    for (const auto& [sender, link] : agent.links) {
      csv << receiver << ',' << sender << ',' << link.sent << ',' << link.dropped << ','
          << link.delayed << ',' << link.late_fused << ',' << link.too_old << '\n';
      total.sent += link.sent;
      total.dropped += link.dropped;
      total.delayed += link.delayed;
      total.late_fused += link.late_fused;
      total.too_old += link.too_old;
    }
  }
  if (!csv) return directory + "/comms.csv: cannot write";
  const nlohmann::ordered_json json = {
      {"sent", total.sent},          {"dropped", total.dropped}, {"delayed", total.delayed},
      {"late_fused", total.late_fused}, {"too_old", total.too_old}, {"replays", replays},
      {"replayed_steps", replayed_steps},
  };
  std::ofstream out(directory + "/comms.json");
  out << json.dump(2) << "\n";
  if (!out) return directory + "/comms.json: cannot write";
  return "";
}

}  // namespace swarm::monitor
