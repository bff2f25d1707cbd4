#pragma once

// Conversions between the DDS samples an agent reads and writes and the pipeline's own types
// (the IDL's plain C structs only: no DDS entity here). Anything from the wire is checked
// here: a non-finite sample is refused (std::nullopt).
#include <optional>
#include <vector>

#include "agent/agent_outbox.h"
#include "agent/comms/virtual_channel.h"
#include "agent/peer_book.h"
#include "agent/pipeline/agent_pipeline.h"
#include "swarm_topics.h"

namespace swarm::agent {

// Encoders are cumulative: increments are differences, so a lost frame loses no distance.
struct EncoderTracker {
  bool initialised = false;
  double left_rad = 0.0;
  double right_rad = 0.0;
  estimation::WheelOdometry Increment(double left, double right);
};

// The frame's odometry (encoder increments by `encoders`, or its velocities), IMU heading
// unless the frame says the robot has none, and its landmark readings.
StepInput ToStepInput(const swarm_msg_SensorFrame& frame, EncoderTracker& encoders);

// A frame taken from the reader, with the sequences it borrows copied so it can wait.
struct OwnedSensorFrame {
  swarm_msg_SensorFrame sample{};
  std::vector<float> ranges;
  std::vector<swarm_msg_PeerSighting> sightings;
  std::vector<swarm_msg_LandmarkSighting> landmark_sightings;
};
OwnedSensorFrame Own(const swarm_msg_SensorFrame& frame);

std::optional<PeerEstimate> FromEstimateMsg(const swarm_msg_PoseEstimate& msg);
std::optional<DetectionOfUs> FromDetectionMsg(const swarm_msg_PeerDetection& msg);

swarm_msg_PeerDetection ToDetectionMsg(const OwnDetection& detection);
// The message borrows `estimate.detected_ids`: keep `estimate` alive until it is written.
swarm_msg_PoseEstimate ToEstimateMsg(const OwnEstimate& estimate);

// The grid's confidences, row-major from the origin cell, as the map message carries them.
std::vector<uint8_t> MapConfidence(const mapping::OccupancyGrid& grid);
// The message borrows `confidence` (MapConfidence(grid)): keep it alive until it is written.
swarm_msg_OccupancyMap ToMapMsg(int robot_id, int64_t step, const mapping::OccupancyGrid& grid,
                                const std::vector<uint8_t>& confidence);

// The message borrows `links` (CommsLinks(channel)): keep it alive until it is written.
std::vector<swarm_msg_CommsLink> CommsLinks(const comms::VirtualChannel& channel);
swarm_msg_CommsStats ToCommsStatsMsg(int robot_id, int64_t step, const StepTotals& totals,
                                     const std::vector<swarm_msg_CommsLink>& links);

}  // namespace swarm::agent
