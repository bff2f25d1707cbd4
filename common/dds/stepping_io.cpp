#include "common/dds/stepping_io.h"

namespace swarm::dds {

SteppingIo::SteppingIo(const std::string& dds_config, const std::string& run_id,
                       const std::vector<int>& robot_ids)
    : participant(kDomainId, dds_config, run_id),
      truth_topic(participant),
      estimate_topic(participant),
      status_topic(participant),
      truths(participant, truth_topic),
      status(participant, status_topic),
      estimates(participant, estimate_topic),
      statuses(participant, status_topic),
      waitset(participant) {
  waitset.AttachReader(estimates.handle());
  waitset.AttachReader(statuses.handle());
  for (const int id : robot_ids) {
    frame_topics.push_back(std::make_unique<Topic<swarm_msg_SensorFrame>>(participant, id));
    frames[id] = std::make_unique<Writer<swarm_msg_SensorFrame>>(participant, *frame_topics.back());
  }
}

int SteppingIo::MatchedAgents() const {
  int matched = 0;
  for (const auto& [id, writer] : frames) matched += writer->MatchedReaders() > 0 ? 1 : 0;
  return matched;
}

}  // namespace swarm::dds
