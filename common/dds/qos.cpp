#include "common/dds/qos.h"

namespace swarm::dds {

Qos MakeQos(QosProfile profile) {
  Qos qos(dds_create_qos());
  switch (profile) {
    case QosProfile::kReliableKeepAll:
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
      break;
    case QosProfile::kReliableLatestDurable:
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
  }
  return qos;
}

Qos MakePartitionQos(const std::string& partition) {
  Qos qos(dds_create_qos());
  dds_qset_partition1(qos.get(), partition.c_str());
  return qos;
}

}  // namespace swarm::dds
