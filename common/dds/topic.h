#pragma once

#include <dds/dds.h>

#include <chrono>
#include <functional>
#include <string>

#include "common/dds/dds_error.h"
#include "common/dds/entity.h"
#include "common/dds/participant.h"
#include "common/dds/qos.h"

namespace swarm::dds {

// What we know of each IDL type: its descriptor, topic name and QoS. Specialised in topics.h.
template <typename Msg>
struct TopicTraits;

// Per-robot topics ("swarm/robot_3/sensor_frame") carry one robot's high-rate data, so a
// robot's process receives only its own; the rest are shared ("swarm/pose_estimate").
inline std::string RobotTopicName(const char* name, int robot_id) {
  const std::string full(name);
  const auto slash = full.find('/');
  return full.substr(0, slash) + "/robot_" + std::to_string(robot_id) + full.substr(slash);
}

template <typename Msg>
class Topic {
 public:
  explicit Topic(const Participant& participant) : Topic(participant, TopicTraits<Msg>::kName) {}
  // The per-robot variant of the topic (see RobotTopicName).
  Topic(const Participant& participant, int robot_id)
      : Topic(participant, RobotTopicName(TopicTraits<Msg>::kName, robot_id)) {}

  dds_entity_t handle() const { return topic_.handle(); }
  const std::string& name() const { return name_; }

 private:
  Topic(const Participant& participant, std::string name) : name_(std::move(name)) {
    Qos qos = MakeQos(TopicTraits<Msg>::kQos);
    topic_ = Entity(Check(dds_create_topic(participant.handle(), TopicTraits<Msg>::Descriptor(),
                                           name_.c_str(), qos.get(), nullptr),
                          "dds_create_topic", name_));
  }
  std::string name_;
  Entity topic_;
};

template <typename Msg>
class Writer {
 public:
  Writer(const Participant& participant, const Topic<Msg>& topic) {
    Qos qos = MakeQos(TopicTraits<Msg>::kQos);
    writer_ = Entity(Check(dds_create_writer(participant.publisher(), topic.handle(), qos.get(),
                                             nullptr),
                           "dds_create_writer", TopicTraits<Msg>::kName));
  }

  void Write(const Msg& sample) const {
    Check(dds_write(writer_.handle(), &sample), "dds_write", TopicTraits<Msg>::kName);
  }

  // Number of readers currently matched.
  int MatchedReaders() const {
    dds_publication_matched_status_t status{};
    Check(dds_get_publication_matched_status(writer_.handle(), &status),
          "dds_get_publication_matched_status", TopicTraits<Msg>::kName);
    return static_cast<int>(status.current_count);
  }

  // Blocks until every matched reader acknowledged what was written, or `timeout` passes.
  // Returns false on timeout.
  bool WaitForAcks(std::chrono::milliseconds timeout) const {
    const dds_return_t rc = dds_wait_for_acks(writer_.handle(), DDS_MSECS(timeout.count()));
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    Check(rc, "dds_wait_for_acks", TopicTraits<Msg>::kName);
    return true;
  }

  dds_entity_t handle() const { return writer_.handle(); }

 private:
  Entity writer_;
};

template <typename Msg>
class Reader {
 public:
  Reader(const Participant& participant, const Topic<Msg>& topic) {
    Qos qos = MakeQos(TopicTraits<Msg>::kQos);
    reader_ = Entity(Check(dds_create_reader(participant.subscriber(), topic.handle(), qos.get(),
                                             nullptr),
                           "dds_create_reader", TopicTraits<Msg>::kName));
  }

  // Takes everything available and calls `on_sample` for each sample that carries data
  // (samples that only signal an instance state change are skipped). Returns the count.
  int TakeEach(const std::function<void(const Msg&)>& on_sample) const {
    constexpr int kBatch = 64;
    int delivered = 0;
    for (;;) {
      void* samples[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      const int n = Check(dds_take(reader_.handle(), samples, infos, kBatch, kBatch), "dds_take",
                          TopicTraits<Msg>::kName);
      for (int i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          on_sample(*static_cast<const Msg*>(samples[i]));
          ++delivered;
        }
      }
      if (n > 0) dds_return_loan(reader_.handle(), samples, n);
      if (n < kBatch) return delivered;
    }
  }

  int MatchedWriters() const {
    dds_subscription_matched_status_t status{};
    Check(dds_get_subscription_matched_status(reader_.handle(), &status),
          "dds_get_subscription_matched_status", TopicTraits<Msg>::kName);
    return static_cast<int>(status.current_count);
  }

  dds_entity_t handle() const { return reader_.handle(); }

 private:
  Entity reader_;
};

}  // namespace swarm::dds
