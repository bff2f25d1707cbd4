#pragma once

// The project's topics: one place that names each topic and chooses its QoS. The topics
// table of docs/architecture.md mirrors this file.

#include "common/dds/topic.h"
#include "swarm_topics.h"

namespace swarm::dds {

// Per robot (swarm/robot_<id>/sensor_frame). Lockstep needs every frame: a lost frame would
// stall the world until the stall timeout.
template <>
struct TopicTraits<swarm_msg_SensorFrame> {
  static constexpr const char* kName = "swarm/sensor_frame";
  static constexpr QosProfile kQos = QosProfile::kReliableKeepAll;
  static const dds_topic_descriptor_t* Descriptor() { return &swarm_msg_SensorFrame_desc; }
};

// The monitor's reference: every sample is scored, none may be lost.
template <>
struct TopicTraits<swarm_msg_GroundTruth> {
  static constexpr const char* kName = "swarm/ground_truth";
  static constexpr QosProfile kQos = QosProfile::kReliableKeepAll;
  static const dds_topic_descriptor_t* Descriptor() { return &swarm_msg_GroundTruth_desc; }
};

// Estimates are the lockstep "step done" report and the monitor's scored data.
template <>
struct TopicTraits<swarm_msg_PoseEstimate> {
  static constexpr const char* kName = "swarm/pose_estimate";
  static constexpr QosProfile kQos = QosProfile::kReliableKeepAll;
  static const dds_topic_descriptor_t* Descriptor() { return &swarm_msg_PoseEstimate_desc; }
};

// Peer-to-peer relative measurements. Reliable so lockstep stays deterministic (the target
// waits for what the estimate's detected_ids announce); loss is injected by our own comms
// layer, where it is counted.
template <>
struct TopicTraits<swarm_msg_PeerDetection> {
  static constexpr const char* kName = "swarm/peer_detection";
  static constexpr QosProfile kQos = QosProfile::kReliableKeepAll;
  static const dds_topic_descriptor_t* Descriptor() { return &swarm_msg_PeerDetection_desc; }
};

// Cumulative counters: only the newest per agent matters, and a late monitor still gets it.
template <>
struct TopicTraits<swarm_msg_CommsStats> {
  static constexpr const char* kName = "swarm/comms_stats";
  static constexpr QosProfile kQos = QosProfile::kReliableLatestDurable;
  static const dds_topic_descriptor_t* Descriptor() { return &swarm_msg_CommsStats_desc; }
};

// Large and slow: only the newest map per robot matters, and a late monitor still gets it.
template <>
struct TopicTraits<swarm_msg_OccupancyMap> {
  static constexpr const char* kName = "swarm/occupancy_map";
  static constexpr QosProfile kQos = QosProfile::kReliableLatestDurable;
  static const dds_topic_descriptor_t* Descriptor() { return &swarm_msg_OccupancyMap_desc; }
};

// Lifecycle: late joiners must see who is ready and whether the trial has finished.
template <>
struct TopicTraits<swarm_msg_ProcessStatus> {
  static constexpr const char* kName = "swarm/process_status";
  static constexpr QosProfile kQos = QosProfile::kReliableLatestDurable;
  static const dds_topic_descriptor_t* Descriptor() { return &swarm_msg_ProcessStatus_desc; }
};

}  // namespace swarm::dds
