#pragma once

#include <optional>
#include <vector>

#include "common/datasets/mrclam_dataset.h"
#include "common/geometry/diff_drive.h"

namespace swarm::tools {

// A robot's Vicon track, interpolated: position linearly, heading along the shorter arc.
// Where two samples are more than `max_gap_s` apart (a dropout) or outside the track there is
// no truth: At() returns nothing, and nothing is scored there.
class TruthTrack {
 public:
  explicit TruthTrack(const std::vector<datasets::TruthSample>* samples, double max_gap_s = 0.25)
      : samples_(samples), max_gap_s_(max_gap_s) {}

  std::optional<Pose2> At(double t_s) const;
  double begin_s() const;
  double end_s() const;

 private:
  const std::vector<datasets::TruthSample>* samples_;
  double max_gap_s_;
};

}  // namespace swarm::tools
