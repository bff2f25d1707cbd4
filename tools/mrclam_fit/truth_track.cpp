#include "tools/mrclam_fit/truth_track.h"

#include <algorithm>
#include <limits>

#include "common/geometry/angle.h"

namespace swarm::tools {

std::optional<Pose2> TruthTrack::At(double t_s) const {
  const std::vector<datasets::TruthSample>& s = *samples_;
  if (s.empty() || t_s < s.front().t_s || t_s > s.back().t_s) return std::nullopt;
  const auto after = std::lower_bound(
      s.begin(), s.end(), t_s,
      [](const datasets::TruthSample& sample, double t) { return sample.t_s < t; });
  if (after == s.begin()) return Pose2(after->x_m, after->y_m, WrapAngle(after->theta_rad));
  const auto before = after - 1;
  const double span = after->t_s - before->t_s;
  if (span > max_gap_s_) return std::nullopt;
  const double f = span > 0 ? (t_s - before->t_s) / span : 0.0;
  const double turn = WrapAngle(after->theta_rad - before->theta_rad);
  return Pose2(before->x_m + f * (after->x_m - before->x_m),
               before->y_m + f * (after->y_m - before->y_m),
               WrapAngle(before->theta_rad + f * turn));
}

double TruthTrack::begin_s() const {
  return samples_->empty() ? std::numeric_limits<double>::infinity() : samples_->front().t_s;
}

double TruthTrack::end_s() const {
  return samples_->empty() ? -std::numeric_limits<double>::infinity() : samples_->back().t_s;
}

}  // namespace swarm::tools
