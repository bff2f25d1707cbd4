#include "agent/peer_book.h"

#include <algorithm>

namespace swarm::agent {

PeerBook::PeerBook(int own_id, const std::vector<int>& peer_ids, int64_t history_steps)
    : own_id_(own_id), history_steps_(history_steps) {
  for (const int id : peer_ids) {
    if (id == own_id) continue;
    peers_.insert(id);
    alive_.insert(id);
  }
}

void PeerBook::AddEstimate(const PeerEstimate& estimate, double release_s) {
  if (!peers_.count(estimate.robot_id)) return;
  alive_.insert(estimate.robot_id);  // a peer that reports again is back
  const auto& ids = estimate.detected_ids;
  arrived_estimates_[{estimate.robot_id, estimate.step}] =
      std::find(ids.begin(), ids.end(), own_id_) != ids.end();
  if (release_s >= 0.0) {
    pending_estimates_[{estimate.robot_id, estimate.step}] = {estimate, release_s};
  }
  Trim(estimate.step);
}

void PeerBook::AddDetection(const DetectionOfUs& detection, double release_s) {
  if (!peers_.count(detection.detector_id)) return;
  arrived_detections_.insert({detection.detector_id, detection.step});
  if (release_s >= 0.0) {
    pending_detections_[{detection.detector_id, detection.step}] = {detection, release_s};
  }
}

void PeerBook::AddOwnSightings(int64_t step, std::vector<OwnSighting> sightings) {
  if (!sightings.empty()) own_sightings_[step] = std::move(sightings);
  // Kept four windows long: an estimate that old is refused by the pipeline's history anyway,
  // and it still finds its sighting to be counted as too old rather than vanish.
  std::erase_if(own_sightings_,
                [&](const auto& entry) { return entry.first < step - 4 * history_steps_; });
}

void PeerBook::MarkGone(int peer_id) { alive_.erase(peer_id); }

bool PeerBook::Complete(int64_t step, std::vector<int>* missing) const {
  bool complete = true;
  for (const int peer : alive_) {
    const auto estimate = arrived_estimates_.find({peer, step});
    bool have = estimate != arrived_estimates_.end();
    if (have && estimate->second && !arrived_detections_.count({peer, step})) have = false;
    if (!have) {
      complete = false;
      if (missing != nullptr) missing->push_back(peer);
    }
  }
  return complete;
}

std::vector<PeerGroup> PeerBook::TakeReleased(double now_s, int64_t max_step,
                                              const Eigen::Matrix2d& own_sensor_covariance) {
  std::map<int64_t, PeerGroup> groups;
  const auto released = [&](double release_s, int64_t step) {
    return release_s <= now_s && step <= max_step;
  };
  for (auto it = pending_detections_.begin(); it != pending_detections_.end();) {
    const DetectionOfUs& d = it->second.message;
    if (!released(it->second.release_s, d.step)) {
      ++it;
      continue;
    }
    PeerGroup& group = groups[d.step];
    group.step = d.step;
    group.items.push_back({d.detector_id, true,
                           {d.range_bearing, d.sensor_covariance, d.detector_pose,
                            d.detector_covariance}});
    it = pending_detections_.erase(it);
  }
  for (auto it = pending_estimates_.begin(); it != pending_estimates_.end();) {
    const PeerEstimate& e = it->second.message;
    if (!released(it->second.release_s, e.step)) {
      ++it;
      continue;
    }
    auto& latest = latest_[e.robot_id];
    if (e.step >= latest.step) latest = e;
    if (const auto own = own_sightings_.find(e.step); own != own_sightings_.end()) {
      for (const OwnSighting& sighting : own->second) {
        if (sighting.target_id != e.robot_id) continue;
        PeerGroup& group = groups[e.step];
        group.step = e.step;
        group.items.push_back({e.robot_id, false,
                               {sighting.range_bearing, own_sensor_covariance, e.pose,
                                e.covariance}});
      }
    }
    it = pending_estimates_.erase(it);
  }
  std::vector<PeerGroup> ordered;
  ordered.reserve(groups.size());
  for (auto& [step, group] : groups) ordered.push_back(std::move(group));
  return ordered;
}

std::vector<Eigen::Vector2d> PeerBook::LatestPositions() const {
  std::vector<Eigen::Vector2d> positions;
  for (const auto& [id, estimate] : latest_) positions.push_back(estimate.pose.head<2>());
  return positions;
}

void PeerBook::Trim(int64_t newest_step) {
  const int64_t oldest = newest_step - history_steps_;
  std::erase_if(arrived_estimates_, [&](const auto& entry) { return entry.first.second < oldest; });
  std::erase_if(arrived_detections_, [&](const auto& entry) { return entry.second < oldest; });
}

}  // namespace swarm::agent
