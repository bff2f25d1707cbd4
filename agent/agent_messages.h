#pragma once

// Conversions between the DDS samples an agent reads and writes and the pipeline's own types.
// Anything from the wire is checked here: a non-finite sample is refused (std::nullopt).
#include <optional>
#include <vector>

#include "agent/comms/virtual_channel.h"
#include "agent/peer_book.h"
#include "agent/pipeline/agent_pipeline.h"
#include "common/dds/topics.h"
#include "scenario.pb.h"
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

swarm_msg_PeerDetection ToDetectionMsg(int robot_id, const swarm_msg_PeerSighting& sighting,
                                       int64_t step, double stamp_s,
                                       const config::PeerSensor& sensor,
                                       const AgentPipeline& pipeline);
// `detected_ids` is borrowed by the message: keep it alive until the message is written.
swarm_msg_PoseEstimate ToEstimateMsg(int robot_id, int64_t step, double stamp_s,
                                     const AgentPipeline& pipeline,
                                     const std::vector<int32_t>& detected_ids);

void PublishMap(const dds::Writer<swarm_msg_OccupancyMap>& writer, int robot_id, int64_t step,
                const mapping::OccupancyGrid& grid);

void PublishCommsStats(const dds::Writer<swarm_msg_CommsStats>& writer, int robot_id, int64_t step,
                       const comms::VirtualChannel& channel, const StepTotals& totals);

}  // namespace swarm::agent
