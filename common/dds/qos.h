#pragma once

#include <dds/dds.h>

#include <memory>
#include <string>

namespace swarm::dds {

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

// The QoS profiles of our topics. Which topic uses which is decided in topics.h.
enum class QosProfile {
  kReliableKeepAll,        // nothing may be lost (lockstep data, estimates for the monitor)
  kReliableLatestDurable,  // only the newest per robot matters, late joiners get it (maps, lifecycle)
};

Qos MakeQos(QosProfile profile);
Qos MakePartitionQos(const std::string& partition);

}  // namespace swarm::dds
