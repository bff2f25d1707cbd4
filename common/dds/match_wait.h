#pragma once

#include <dds/dds.h>

#include <chrono>
#include <functional>
#include <vector>

#include "common/dds/entity.h"
#include "common/dds/participant.h"
#include "common/dds/topic.h"

namespace swarm::dds {

// Waits until writers have matched enough readers and readers enough writers, woken by DDS's
// own publication/subscription-matched statuses (a WaitSet on the entities themselves), not by
// polling. While it exists, each watched entity's status mask is the matched status alone;
// the destructor restores the masks (read conditions on the readers are not affected).
class MatchWait {
 public:
  explicit MatchWait(const Participant& participant);
  ~MatchWait();
  MatchWait(const MatchWait&) = delete;
  MatchWait& operator=(const MatchWait&) = delete;

  // `writer` must come to at least `readers` matched readers.
  template <typename Msg>
  void Require(const Writer<Msg>& writer, int readers) {
    Add(writer.handle(), /*is_writer=*/true, readers);
  }
  // `reader` must come to at least `writers` matched writers.
  template <typename Msg>
  void Require(const Reader<Msg>& reader, int writers) {
    Add(reader.handle(), /*is_writer=*/false, writers);
  }

  // Blocks until every requirement holds (true), or `deadline` passes or `stop()` turns true
  // (false). `stop` is checked at least every `stop_check` of waiting.
  bool Wait(std::chrono::steady_clock::time_point deadline, const std::function<bool()>& stop,
            std::chrono::milliseconds stop_check = std::chrono::milliseconds(100));
  bool Satisfied() const;

 private:
  struct Watched {
    dds_entity_t entity;
    bool is_writer;
    int wanted;
    uint32_t saved_mask;
  };
  void Add(dds_entity_t entity, bool is_writer, int wanted);
  // Reads the current match count (and clears the triggered status).
  static int Matched(const Watched& watched);

  Entity waitset_;
  std::vector<Watched> watched_;
};

}  // namespace swarm::dds
