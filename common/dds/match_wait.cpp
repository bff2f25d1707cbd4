#include "common/dds/match_wait.h"

#include <algorithm>

#include "common/dds/dds_error.h"

namespace swarm::dds {

MatchWait::MatchWait(const Participant& participant)
    : waitset_(Check(dds_create_waitset(participant.handle()), "dds_create_waitset")) {}

MatchWait::~MatchWait() {
  for (const Watched& watched : watched_) {
    dds_waitset_detach(waitset_.handle(), watched.entity);
    dds_set_status_mask(watched.entity, watched.saved_mask);
  }
}

void MatchWait::Add(dds_entity_t entity, bool is_writer, int wanted) {
  uint32_t saved_mask = 0;
  Check(dds_get_status_mask(entity, &saved_mask), "dds_get_status_mask");
  Check(dds_set_status_mask(entity, is_writer ? DDS_PUBLICATION_MATCHED_STATUS
                                              : DDS_SUBSCRIPTION_MATCHED_STATUS),
        "dds_set_status_mask");
  watched_.push_back({entity, is_writer, wanted, saved_mask});
  Check(dds_waitset_attach(waitset_.handle(), entity, entity), "dds_waitset_attach");
}

int MatchWait::Matched(const Watched& watched) {
  if (watched.is_writer) {
    dds_publication_matched_status_t status{};
    Check(dds_get_publication_matched_status(watched.entity, &status),
          "dds_get_publication_matched_status");
    return static_cast<int>(status.current_count);
  }
  dds_subscription_matched_status_t status{};
  Check(dds_get_subscription_matched_status(watched.entity, &status),
        "dds_get_subscription_matched_status");
  return static_cast<int>(status.current_count);
}

bool MatchWait::Satisfied() const {
  // Every status is read (and so cleared) on each pass, so the WaitSet wakes only on news.
  bool all = true;
  for (const Watched& watched : watched_) all = Matched(watched) >= watched.wanted && all;
  return all;
}

bool MatchWait::Wait(std::chrono::steady_clock::time_point deadline,
                     const std::function<bool()>& stop, std::chrono::milliseconds stop_check) {
  using Clock = std::chrono::steady_clock;
  while (!Satisfied()) {
    const auto now = Clock::now();
    if (now >= deadline || stop()) return false;
    const auto slice = std::min<Clock::duration>(deadline - now, stop_check);
    Check(dds_waitset_wait(waitset_.handle(), nullptr, 0,
                           std::chrono::duration_cast<std::chrono::nanoseconds>(slice).count()),
          "dds_waitset_wait");
  }
  return true;
}

}  // namespace swarm::dds
