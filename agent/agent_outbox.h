#pragma once

// What an agent publishes, in its own types, and the interface it publishes through: the DDS
// adapter (AgentIo) writes it to the topics, a test keeps it.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "agent/comms/virtual_channel.h"
#include "agent/core/mapping/occupancy_grid.h"
#include "agent/pipeline/agent_pipeline.h"
#include "common/geometry/diff_drive.h"

namespace swarm::agent {

// Our estimate after a step (world frame), with the totals of what the filter fused so far.
struct OwnEstimate {
  int robot_id = 0;
  int64_t step = 0;
  double stamp_s = 0.0;
  Pose2 pose = Pose2::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  int64_t fused_total = 0;
  int64_t gated_total = 0;
  int64_t rejected_total = 0;
  std::vector<int32_t> detected_ids;  // whom we saw at this step (each has an OwnDetection)
};

// One of our sightings of a peer, sent to that peer with our estimate at the stamp.
struct OwnDetection {
  int detector_id = 0;  // us
  int target_id = 0;
  int64_t step = 0;
  double stamp_s = 0.0;
  double range_m = 0.0;      // centre to centre
  double bearing_rad = 0.0;  // in our frame
  double range_sigma_m = 0.0;  // our sensor's noise (1 sigma)
  double bearing_sigma_rad = 0.0;
  Pose2 detector_pose = Pose2::Zero();
  Eigen::Matrix3d detector_covariance = Eigen::Matrix3d::Identity();
};

// Where an agent's step logic publishes. Calls come in the order the messages are to be
// written: a step's detections, then its estimate (which names whom the detections are of).
class AgentOutbox {
 public:
  virtual ~AgentOutbox() = default;
  virtual void PublishEstimate(const OwnEstimate& estimate) = 0;
  virtual void PublishDetection(const OwnDetection& detection) = 0;
  virtual void PublishMap(int64_t step, const mapping::OccupancyGrid& grid) = 0;
  // What the virtual channel did on each link into us, and the pipeline's replay counters.
  virtual void PublishCommsStats(int64_t step, const comms::VirtualChannel& channel,
                                 const StepTotals& totals) = 0;
};

}  // namespace swarm::agent
