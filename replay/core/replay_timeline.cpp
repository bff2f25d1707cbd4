#include "replay/core/replay_timeline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "common/geometry/angle.h"

namespace swarm::replay {
namespace {

// The integral of a piecewise-constant signal (each sample holds until the next; zero before
// the first and after the last) from the first sample to any time, by prefix sums.
class StepIntegral {
 public:
  // `delay_s` shifts every sample's time.
  StepIntegral(const std::vector<datasets::OdometrySample>& samples, bool turn, double delay_s)
      : samples_(samples), turn_(turn), delay_s_(delay_s) {
    prefix_.reserve(samples.size());
    double sum = 0.0;
    for (size_t i = 0; i < samples.size(); ++i) {
      prefix_.push_back(sum);
      if (i + 1 < samples.size()) sum += Value(i) * (samples[i + 1].t_s - samples[i].t_s);
    }
  }

  // Integral from -inf to `at_s` (in the delayed time).
  double At(double at_s) const {
    const double t_s = at_s - delay_s_;
    if (samples_.empty() || t_s <= samples_.front().t_s) return 0.0;
    const auto after = std::upper_bound(
        samples_.begin(), samples_.end(), t_s,
        [](double t, const datasets::OdometrySample& s) { return t < s.t_s; });
    const size_t i = static_cast<size_t>(after - samples_.begin()) - 1;
    // The last command holds for nothing after it: the log ends there.
    if (i + 1 == samples_.size()) return prefix_[i];
    return prefix_[i] + Value(i) * (t_s - samples_[i].t_s);
  }

 private:
  double Value(size_t i) const { return turn_ ? samples_[i].w_radps : samples_[i].v_mps; }
  const std::vector<datasets::OdometrySample>& samples_;
  bool turn_;
  double delay_s_;
  std::vector<double> prefix_;
};

bool AddSighting(std::vector<ReplaySighting>& list, const ReplaySighting& sighting) {
  for (const ReplaySighting& existing : list) {
    if (existing.subject == sighting.subject) return false;
  }
  list.push_back(sighting);
  return true;
}

}  // namespace

std::optional<Pose2> InterpolateTruth(const std::vector<datasets::TruthSample>& truth, double t_s,
                                      double max_gap_s) {
  if (truth.empty() || t_s < truth.front().t_s || t_s > truth.back().t_s) return std::nullopt;
  auto after = std::lower_bound(truth.begin(), truth.end(), t_s,
                                [](const datasets::TruthSample& s, double t) { return s.t_s < t; });
  if (after == truth.end()) return std::nullopt;
  if (after->t_s == t_s) return Pose2(after->x_m, after->y_m, after->theta_rad);
  const auto before = after - 1;
  const double gap = after->t_s - before->t_s;
  if (!(gap > 0.0) || gap > max_gap_s) return std::nullopt;
  const double a = (t_s - before->t_s) / gap;
  const double turn = WrapAngle(after->theta_rad - before->theta_rad);
  return Pose2(before->x_m + a * (after->x_m - before->x_m),
               before->y_m + a * (after->y_m - before->y_m),
               WrapAngle(before->theta_rad + a * turn));
}

namespace {

bool ValidOptions(const ReplayOptions& options) {
  return options.step_s > 0.0 && options.start_offset_s >= 0.0 && options.duration_s > 0.0 &&
         options.max_truth_gap_s > 0.0 && options.min_range_m >= 0.0 &&
         options.max_range_m > options.min_range_m && std::isfinite(options.odometry_delay_s) &&
         std::isfinite(options.camera_latency_s);
}

// The logs of `robot_ids` (empty: every robot of the dataset), or the error.
std::string SelectLogs(const datasets::MrclamDataset& dataset, const std::vector<int>& robot_ids,
                       std::vector<const datasets::RobotLog*>* logs) {
  if (robot_ids.empty()) {
    for (const datasets::RobotLog& log : dataset.robots) logs->push_back(&log);
  }
  for (const int id : robot_ids) {
    const datasets::RobotLog* log = dataset.robot(id);
    if (log == nullptr) {
      return dataset.folder + ": no robot " + std::to_string(id) +
             " in this dataset (its robots are the subjects of Barcodes.dat that are not "
             "landmarks)";
    }
    logs->push_back(log);
  }
  if (logs->empty()) return dataset.folder + ": the dataset has no robot";
  for (const datasets::RobotLog* log : *logs) {
    if (log->odometry.empty()) {
      return dataset.folder + ": Robot" + std::to_string(log->subject) +
             "_Odometry.dat has no samples";
    }
  }
  return "";
}

// Step 0 is the first odometry sample of any replayed robot (plus the offset); the last step
// is the last one every robot still has odometry for. Returns "" or the error.
std::string PlaceSteps(const datasets::MrclamDataset& dataset,
                       const std::vector<const datasets::RobotLog*>& logs,
                       const ReplayOptions& options, ReplayTimeline* timeline) {
  double first = std::numeric_limits<double>::infinity();
  double last = std::numeric_limits<double>::infinity();
  for (const datasets::RobotLog* log : logs) {
    first = std::min(first, log->odometry.front().t_s);
    last = std::min(last, log->odometry.back().t_s);
  }
  timeline->step_s = options.step_s;
  timeline->start_time_s = first + options.start_offset_s;
  const double span_s = std::min(last - timeline->start_time_s, options.duration_s);
  if (!(span_s > options.step_s)) {
    return dataset.folder + ": nothing to replay: the robots' odometry overlaps for " +
           std::to_string(last - first) + " s, start_offset_s is " +
           std::to_string(options.start_offset_s);
  }
  timeline->last_step = static_cast<int64_t>(std::floor(span_s / options.step_s + 1e-9));
  return "";
}

// Each step's truth and mean commanded velocities over the step before it.
void FillMotion(const datasets::RobotLog& log, const ReplayOptions& options,
                const ReplayTimeline& timeline, ReplayRobot* robot) {
  const double t0 = timeline.start_time_s;
  robot->frames.resize(static_cast<size_t>(timeline.last_step + 1));
  const StepIntegral distance(log.odometry, false, options.odometry_delay_s);
  const StepIntegral turn(log.odometry, true, options.odometry_delay_s);
  for (int64_t k = 0; k <= timeline.last_step; ++k) {
    ReplayFrame& frame = robot->frames[static_cast<size_t>(k)];
    frame.step = k;
    frame.stamp_s = static_cast<double>(k) * options.step_s;
    frame.truth = InterpolateTruth(log.truth, t0 + frame.stamp_s, options.max_truth_gap_s);
    if (frame.truth) ++robot->truth_steps;
    if (k == 0) continue;
    frame.interval_s = options.step_s;
    const double a = t0 + static_cast<double>(k - 1) * options.step_s;
    const double b = t0 + frame.stamp_s;
    frame.velocity_m_s = (distance.At(b) - distance.At(a)) / options.step_s;
    frame.turn_rate_rad_s = (turn.At(b) - turn.At(a)) / options.step_s;
  }
}

// Every camera reading into the step nearest its (latency-corrected) stamp, range-bias
// corrected; what is left out is counted by reason.
void FillSightings(const datasets::RobotLog& log, const ReplayOptions& options,
                   const std::set<int>& replayed, ReplayTimeline& timeline, ReplayRobot* robot) {
  for (const datasets::MeasurementSample& m : log.measurements) {
    const double k_real = (m.t_s - options.camera_latency_s - timeline.start_time_s) / options.step_s;
    const auto k = static_cast<int64_t>(std::llround(k_real));
    if (k < 0 || k > timeline.last_step) {
      ++robot->sightings.outside_window;
      continue;
    }
    if (m.subject == log.subject) {
      ++robot->sightings.own_barcode;
      continue;
    }
    const bool is_landmark = timeline.landmarks.count(m.subject) > 0;
    if (!is_landmark && !replayed.count(m.subject)) {
      ++robot->sightings.not_replayed;
      continue;
    }
    const double b = WrapAngle(m.bearing_rad);
    const double range_m = m.range_m - (options.range_bias_m[0] + options.range_bias_m[1] * b +
                                        options.range_bias_m[2] * b * b) -
                           (is_landmark ? 0.0 : options.robot_range_bias_m);
    if (!(range_m >= options.min_range_m && range_m <= options.max_range_m)) {
      ++robot->sightings.out_of_range;
      continue;
    }
    ReplayFrame& frame = robot->frames[static_cast<size_t>(k)];
    const ReplaySighting sighting{m.subject, range_m, b};
    if (!AddSighting(is_landmark ? frame.landmarks : frame.robots, sighting)) {
      ++robot->sightings.duplicate;
    } else if (is_landmark) {
      ++robot->sightings.used_landmark;
    } else {
      ++robot->sightings.used_robot;
    }
  }
}

}  // namespace

ReplayBuildResult BuildReplayTimeline(const datasets::MrclamDataset& dataset,
                                      const ReplayOptions& options,
                                      const std::vector<int>& robot_ids) {
  ReplayBuildResult result;
  if (!ValidOptions(options)) {
    result.error = "replay options: step_s, duration_s, max_truth_gap_s > 0, start_offset_s >= 0, "
                   "0 <= min_range_m < max_range_m, delays finite";
    return result;
  }
  std::vector<const datasets::RobotLog*> logs;
  ReplayTimeline timeline;
  if (std::string error = SelectLogs(dataset, robot_ids, &logs); !error.empty()) {
    result.error = error;
    return result;
  }
  if (std::string error = PlaceSteps(dataset, logs, options, &timeline); !error.empty()) {
    result.error = error;
    return result;
  }
  for (const datasets::LandmarkSurvey& landmark : dataset.landmarks) {
    timeline.landmarks[landmark.subject] = landmark;
  }
  std::set<int> replayed;
  for (const datasets::RobotLog* log : logs) replayed.insert(log->subject);

  const double t0 = timeline.start_time_s;
  for (const datasets::RobotLog* log : logs) {
    ReplayRobot robot;
    robot.id = log->subject;
    const std::optional<Pose2> start = InterpolateTruth(log->truth, t0, options.max_truth_gap_s);
    if (!start) {
      result.error = dataset.folder + ": Robot" + std::to_string(log->subject) +
                     "_Groundtruth.dat has no truth at the replay's start (t = " +
                     std::to_string(t0) + " s): its start pose is unknown (try start_offset_s)";
      return result;
    }
    robot.start = *start;
    robot.first_odometry_s = log->odometry.front().t_s + options.odometry_delay_s - t0;
    robot.truth_end_s = log->truth.empty() ? 0.0 : log->truth.back().t_s - t0;
    robot.sightings.unknown_barcode = log->unknown_barcode_count();
    FillMotion(*log, options, timeline, &robot);
    FillSightings(*log, options, replayed, timeline, &robot);
    timeline.robots.push_back(std::move(robot));
  }
  result.timeline = std::move(timeline);
  return result;
}

}  // namespace swarm::replay
