#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "agent/pipeline/peer_measurements.h"
#include "common/geometry/diff_drive.h"

namespace swarm::agent {

// A peer's estimate as it arrived (world frame).
struct PeerEstimate {
  int robot_id = 0;
  int64_t step = 0;
  Pose2 pose = Pose2::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  std::vector<int> detected_ids;  // whom that peer saw at that step
};

// A peer's detection of us, with the detector's estimate at the stamp.
struct DetectionOfUs {
  int detector_id = 0;
  int64_t step = 0;
  Eigen::Vector2d range_bearing = Eigen::Vector2d::Zero();
  Eigen::Matrix2d sensor_covariance = Eigen::Matrix2d::Identity();
  Pose2 detector_pose = Pose2::Zero();
  Eigen::Matrix3d detector_covariance = Eigen::Matrix3d::Identity();
};

// One of our own sightings.
struct OwnSighting {
  int target_id = 0;
  Eigen::Vector2d range_bearing = Eigen::Vector2d::Zero();
};

// What one agent knows of its peers: which messages arrived (for the lockstep rule), which
// of them the comms channel has released to us by now (for fusion), who is alive. Pure
// bookkeeping (no DDS), so both rules can be tested alone.
class PeerBook {
 public:
  // Arrivals and our own sightings are remembered for `history_steps` steps.
  PeerBook(int own_id, const std::vector<int>& peer_ids, int64_t history_steps = 64);

  // Every message that arrived over DDS is noted; `release_s` is when the channel lets us use
  // it (sim time), or negative when the channel dropped it.
  void AddEstimate(const PeerEstimate& estimate, double release_s = 0.0);
  void AddDetection(const DetectionOfUs& detection, double release_s = 0.0);
  void AddOwnSightings(int64_t step, std::vector<OwnSighting> sightings);
  void MarkGone(int peer_id);                // finished, failed or stalled
  // Lockstep: every live peer's estimate of `step` arrived, and every detection of us those
  // estimates announce (dropped or not). Peers still missing go to `missing` when not null.
  bool Complete(int64_t step, std::vector<int>* missing = nullptr) const;

  // The peer measurements released by `now_s` with stamps up to `max_step`, not handed out
  // before, by stamp (oldest first): peers' detections of us, and our sightings joined with
  // the seen peers' estimates of the same step (a sighting whose estimate never comes is
  // never fused).
  std::vector<PeerGroup> TakeReleased(double now_s, int64_t max_step,
                                      const Eigen::Matrix2d& own_sensor_covariance);

  // The newest released position of every peer (for the mapper's mask).
  std::vector<Eigen::Vector2d> LatestPositions() const;
  bool alive(int peer_id) const { return alive_.count(peer_id) > 0; }
  bool known(int peer_id) const { return peers_.count(peer_id) > 0; }

 private:
  template <typename T>
  struct Pending {
    T message;
    double release_s;
  };
  void Trim(int64_t newest_step);

  int own_id_;
  int64_t history_steps_;
  std::set<int> peers_;
  std::set<int> alive_;
  std::map<std::pair<int, int64_t>, bool> arrived_estimates_;  // (peer, step) -> saw us
  std::set<std::pair<int, int64_t>> arrived_detections_;       // (detector, step)
  std::map<std::pair<int, int64_t>, Pending<PeerEstimate>> pending_estimates_;
  std::map<std::pair<int, int64_t>, Pending<DetectionOfUs>> pending_detections_;
  std::map<int64_t, std::vector<OwnSighting>> own_sightings_;  // by step
  std::map<int, PeerEstimate> latest_;
};

}  // namespace swarm::agent
