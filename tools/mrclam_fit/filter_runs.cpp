#include "tools/mrclam_fit/filter_runs.h"

#include <algorithm>
#include <Eigen/Cholesky>
#include <cmath>
#include <optional>
#include <span>

#include "agent/core/estimation/joint_pose_ekf.h"
#include "agent/core/estimation/pose_ekf.h"
#include "agent/core/estimation/range_bearing.h"
#include "common/geometry/angle.h"

namespace swarm::tools {
namespace {

using estimation::CorrectionReport;
using estimation::JointObservation;
using estimation::JointPoseEkf;
using estimation::Measurement;
using estimation::PoseEkf;

// What drives the filters, in time order. At equal times commands come first, then sightings,
// then the scoring tick.
struct Event {
  enum Kind { kCommand = 0, kSightings = 1, kTick = 2 };
  double t_s = 0;
  Kind kind = kTick;
  int robot = 0;
  size_t first = 0;  // odometry or measurement index
  size_t count = 0;  // measurements in the group (one camera frame)
};

std::vector<Event> Events(const datasets::MrclamDataset& dataset, const RunOptions& options) {
  std::vector<Event> events;
  for (size_t r = 0; r < dataset.robots.size(); ++r) {
    const datasets::RobotLog& log = dataset.robots[r];
    for (size_t i = 0; i < log.odometry.size(); ++i) {
      events.push_back({log.odometry[i].t_s + options.noise.odometry_delay_s, Event::kCommand,
                        static_cast<int>(r), i, 1});
    }
    for (size_t i = 0; i < log.measurements.size();) {
      size_t j = i + 1;
      while (j < log.measurements.size() && log.measurements[j].t_s == log.measurements[i].t_s) ++j;
      events.push_back({log.measurements[i].t_s, Event::kSightings, static_cast<int>(r), i, j - i});
      i = j;
    }
  }
  for (double t = options.score_begin_s; t < options.score_end_s; t += options.score_period_s) {
    events.push_back({t, Event::kTick, -1, 0, 0});
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.t_s != b.t_s ? a.t_s < b.t_s : a.kind < b.kind;
  });
  return events;
}

void Add(const CorrectionReport& report, RunResult* result) {
  result->fused += report.fused;
  result->gated += report.gated;
  result->rejected += report.rejected_invalid;
}

struct Accumulator {
  double e_pos2 = 0, e_head2 = 0, nees = 0, position_nees = 0, heading_nees = 0;
  std::vector<double> nees_samples;
  int n = 0;
};

}  // namespace

const char* RunModeName(RunMode mode) {
  switch (mode) {
    case RunMode::kOdometry:
      return "odometry";
    case RunMode::kLandmarks:
      return "landmarks";
    case RunMode::kGreedyNaive:
      return "greedy-naive";
    case RunMode::kGreedyCi:
      return "greedy-ci";
    case RunMode::kCentralized:
      return "centralized";
  }
  return "?";
}

RunResult RunFilter(const datasets::MrclamDataset& dataset, const std::vector<TruthTrack>& truth,
                    RunMode mode, const RunOptions& options) {
  const int n = static_cast<int>(dataset.robots.size());
  const int landmarks = static_cast<int>(dataset.landmarks.size());
  const CameraModel& camera = options.noise.camera;
  RunResult result;
  result.mode = mode;

  // Start: each robot's first truth sample, P0 = diag(sigma_m^2, sigma_m^2, sigma_rad^2).
  const Eigen::Matrix3d P0 =
      Eigen::Vector3d(options.start_sigma_m * options.start_sigma_m,
                      options.start_sigma_m * options.start_sigma_m,
                      options.start_sigma_rad * options.start_sigma_rad)
          .asDiagonal();
  std::vector<Pose2> start;
  std::vector<double> time(n);
  for (int r = 0; r < n; ++r) {
    const datasets::TruthSample& first = dataset.robots[r].truth.front();
    start.emplace_back(first.x_m, first.y_m, WrapAngle(first.theta_rad));
    time[r] = first.t_s;
  }
  std::vector<PoseEkf> agents;
  for (int r = 0; r < n; ++r) agents.emplace_back(start[r], P0);
  // Centralized: robots 0..n-1, then the landmarks as members that never move.
  std::vector<Pose2> joint_start = start;
  std::vector<Eigen::Matrix3d> joint_P(n, P0);
  for (const datasets::LandmarkSurvey& l : dataset.landmarks) {
    joint_start.emplace_back(l.x_m, l.y_m, 0.0);
    joint_P.push_back(Eigen::Vector3d(std::max(l.sigma_x_m * l.sigma_x_m, 1e-10),
                                      std::max(l.sigma_y_m * l.sigma_y_m, 1e-10), 1.0)
                          .asDiagonal());
  }
  std::optional<JointPoseEkf> joint;
  if (mode == RunMode::kCentralized) joint.emplace(joint_start, joint_P);

  std::vector<estimation::VelocityOdometry> command(n, {0.0, 0.0, 0.0});
  auto predict = [&](int r, double t) {
    while (time[r] < t) {
      estimation::VelocityOdometry u = command[r];
      u.dt_s = std::min(options.max_predict_step_s, t - time[r]);
      if (joint) {
        joint->Predict(r, u, options.noise.velocity);
      } else {
        agents[r].Predict(u, options.noise.velocity);
      }
      time[r] += u.dt_s;
    }
  };
  auto landmark_index = [&](int subject) {
    for (int k = 0; k < landmarks; ++k) {
      if (dataset.landmarks[k].subject == subject) return k;
    }
    return -1;
  };
  auto robot_index = [&](int subject) {
    for (int r = 0; r < n; ++r) {
      if (dataset.robots[r].subject == subject) return r;
    }
    return -1;
  };
  auto sensor_covariance = [&](double range_m) {
    const double sr = camera.RangeSigma(range_m);
    const double sb = camera.sigma_bearing_rad;
    return Eigen::Matrix2d(
        Eigen::Vector2d(sr * sr * camera.range_inflation, sb * sb * camera.bearing_inflation)
            .asDiagonal());
  };

  std::vector<Accumulator> score(n);
  std::vector<Measurement> own, peer;
  std::vector<std::vector<Measurement>> peer_of(n);
  std::vector<JointObservation> observations;
  for (const Event& event : Events(dataset, options)) {
    if (event.t_s > options.score_end_s) break;  // nothing after it is scored
    if (event.kind == Event::kCommand) {
      const datasets::OdometrySample& s = dataset.robots[event.robot].odometry[event.first];
      predict(event.robot, event.t_s);
      command[event.robot] = {s.v_mps, s.w_radps, 0.0};
      continue;
    }
    if (event.kind == Event::kTick) {
      for (int r = 0; r < n; ++r) {
        predict(r, event.t_s);
        const auto true_pose = truth[r].At(event.t_s);
        if (!true_pose) continue;
        const Pose2 estimate = joint ? joint->pose(r) : agents[r].state();
        const Eigen::Matrix3d P = joint ? joint->covariance(r) : agents[r].covariance();
        Eigen::Vector3d e = estimate - *true_pose;
        e[kTheta] = WrapAngle(e[kTheta]);
        Accumulator& a = score[r];
        a.e_pos2 += e.head<2>().squaredNorm();
        a.e_head2 += e[kTheta] * e[kTheta];
        const double nees = e.dot(P.ldlt().solve(e));
        a.nees += nees;
        a.nees_samples.push_back(nees);
        a.position_nees += e.head<2>().dot(P.topLeftCorner<2, 2>().ldlt().solve(e.head<2>()));
        a.heading_nees += e[kTheta] * e[kTheta] / P(kTheta, kTheta);
        ++a.n;
      }
      continue;
    }
    // One camera frame of robot r.
    if (mode == RunMode::kOdometry) continue;
    const int r = event.robot;
    predict(r, event.t_s);
    own.clear();
    observations.clear();
    for (auto& list : peer_of) list.clear();
    const std::vector<datasets::MeasurementSample>& ms = dataset.robots[r].measurements;
    for (size_t i = event.first; i < event.first + event.count; ++i) {
      const datasets::MeasurementSample& m = ms[i];
      const int k = landmark_index(m.subject);
      const int s = k < 0 ? robot_index(m.subject) : -1;
      if (k < 0 && (s < 0 || s == r)) continue;
      const bool robot_target = k < 0;
      if (robot_target && mode == RunMode::kLandmarks) continue;
      const Eigen::Vector2d z(camera.CorrectedRange(m.range_m, m.bearing_rad, robot_target),
                              m.bearing_rad);
      const Eigen::Matrix2d R = sensor_covariance(m.range_m);
      if (joint) {
        if (robot_target) predict(s, event.t_s);
        observations.push_back({JointObservation::Kind::kRangeBearing, r,
                                robot_target ? s : n + k, z, R});
        continue;
      }
      if (!robot_target) {
        const datasets::LandmarkSurvey& l = dataset.landmarks[k];
        estimation::PeerSightingInput input{
            z, R, Pose2(l.x_m, l.y_m, 0.0),
            Eigen::Vector3d(l.sigma_x_m * l.sigma_x_m, l.sigma_y_m * l.sigma_y_m, 1.0)
                .asDiagonal()};
        own.push_back(estimation::MakeDetectorSideMeasurement(input, agents[r].state(), "landmark"));
        continue;
      }
      // A robot sighting, exchanged: both ends fuse it with the other's current estimate.
      predict(s, event.t_s);
      peer_of[r].push_back(estimation::MakeDetectorSideMeasurement(
          {z, R, agents[s].state(), agents[s].covariance()}, agents[r].state(), "we_saw_peer"));
      peer_of[s].push_back(estimation::MakeTargetSideMeasurement(
          {z, R, agents[r].state(), agents[r].covariance()}, agents[s].state(), "peer_saw_us"));
    }
    if (joint) {
      if (!observations.empty()) Add(joint->Correct(observations, options.gate_probability), &result);
      continue;
    }
    // Peers first (CI discounts the prior), the landmarks, independent of everything, last.
    for (int i = 0; i < n; ++i) {
      if (peer_of[i].empty()) continue;
      if (mode == RunMode::kGreedyCi) {
        Add(agents[i].CorrectBySplitCi(peer_of[i], options.gate_probability),
            &result);
      } else {
        Add(agents[i].Correct(peer_of[i], options.gate_probability), &result);
      }
    }
    if (!own.empty()) Add(agents[r].Correct(own, options.gate_probability), &result);
  }

  for (int r = 0; r < n; ++r) {
    RobotScore robot;
    robot.subject = dataset.robots[r].subject;
    robot.samples = score[r].n;
    if (score[r].n > 0) {
      robot.position_rmse_m = std::sqrt(score[r].e_pos2 / score[r].n);
      robot.heading_rmse_rad = std::sqrt(score[r].e_head2 / score[r].n);
      robot.mean_nees = score[r].nees / score[r].n;
      robot.position_nees = score[r].position_nees / score[r].n;
      robot.heading_nees = score[r].heading_nees / score[r].n;
      std::vector<double>& samples = score[r].nees_samples;
      std::nth_element(samples.begin(), samples.begin() + samples.size() / 2, samples.end());
      robot.median_nees = samples[samples.size() / 2];
    }
    result.robots.push_back(robot);
  }
  int scored = 0;
  for (const RobotScore& robot : result.robots) {
    if (robot.samples == 0) continue;
    result.average_position_rmse_m += robot.position_rmse_m;
    result.average_heading_rmse_rad += robot.heading_rmse_rad;
    result.mean_nees += robot.mean_nees;
    result.position_nees += robot.position_nees;
    result.heading_nees += robot.heading_nees;
    result.median_nees += robot.median_nees;
    ++scored;
  }
  if (scored > 0) {
    result.average_position_rmse_m /= scored;
    result.average_heading_rmse_rad /= scored;
    result.mean_nees /= scored;
    result.position_nees /= scored;
    result.heading_nees /= scored;
    result.median_nees /= scored;
  }
  return result;
}

OdometryScales CalibrateOdometryScales(const datasets::MrclamDataset& dataset,
                                       const std::vector<TruthTrack>& truth,
                                       const RunOptions& base) {
  OdometryScales scales;
  auto run = [&](double travel, double turn) {
    RunOptions options = base;
    options.noise.velocity.v_fraction *= travel;
    options.noise.velocity.v_floor *= travel;
    options.noise.velocity.w_fraction *= turn;
    options.noise.velocity.w_floor *= turn;
    ++scales.runs;
    return RunFilter(dataset, truth, RunMode::kLandmarks, options);
  };
  scales.before = run(1.0, 1.0);
  // Each NEES falls as its own scale grows; the other scale moves it less.
  auto solve = [&](bool travel) {
    double low = std::log(0.125), high = std::log(16.0);
    for (int i = 0; i < 7; ++i) {
      const double mid = 0.5 * (low + high);
      const RunResult r = travel ? run(std::exp(mid), scales.turn) : run(scales.travel, std::exp(mid));
      const double excess = travel ? r.position_nees - 2.0 : r.heading_nees - 1.0;
      (excess > 0 ? low : high) = mid;
    }
    (travel ? scales.travel : scales.turn) = std::exp(0.5 * (low + high));
  };
  for (int round = 0; round < 2; ++round) {
    solve(true);
    solve(false);
  }
  scales.after = run(scales.travel, scales.turn);
  return scales;
}

}  // namespace swarm::tools
