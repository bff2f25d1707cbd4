#include "common/dds/stepping_io.h"

#include <chrono>

#include "common/dds/lifecycle.h"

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

bool SteppingIo::Reaches(int ready_agents, int monitors) const {
  return MatchedAgents() >= ready_agents && truths.MatchedReaders() >= monitors;
}

void SteppingIo::SayGoodbye(bool failed, int64_t last_step, double sim_time_s,
                            double duration_s) {
  PublishStatus(status, swarm_msg_ROLE_WORLD, -1,
                failed ? swarm_msg_STATE_FAILED : swarm_msg_STATE_FINISHED, last_step, sim_time_s,
                duration_s);
  for (const auto& [id, writer] : frames) writer->WaitForAcks(std::chrono::seconds(5));
  truths.WaitForAcks(std::chrono::seconds(5));
  status.WaitForAcks(std::chrono::seconds(2));
}

}  // namespace swarm::dds
