#pragma once

// The monitor's DDS boundary: idlc's C samples in, the monitor's own types (core/samples.h)
// out. Values are copied unchanged; nothing is validated here.

#include "monitor/core/samples.h"
#include "swarm_topics.h"

namespace swarm::monitor {

TruthSample FromMsg(const swarm_msg_GroundTruth& msg);
EstimateSample FromMsg(const swarm_msg_PoseEstimate& msg);
MapSample FromMsg(const swarm_msg_OccupancyMap& msg);
SensorSample FromMsg(const swarm_msg_SensorFrame& msg);
DetectionSample FromMsg(const swarm_msg_PeerDetection& msg);

}  // namespace swarm::monitor
