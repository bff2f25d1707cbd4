// centralized: the accuracy ceiling. One joint EKF over every robot's pose, fed every robot's
// sensor frame with no loss and no latency; publishes an estimate per robot per step, so the
// world's lockstep and the monitor treat it like the agents it replaces.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "agent/core/estimation/joint_pose_ekf.h"
#include "agent/scenario_options.h"
#include "common/config/pose_conversion.h"
#include "common/config/scenario_loader.h"
#include "common/dds/dds_error.h"
#include "common/dds/lifecycle.h"
#include "common/dds/sample_helpers.h"
#include "common/dds/topics.h"
#include "common/dds/waitset.h"
#include "common/process/exit_codes.h"
#include "common/process/flags.h"
#include "common/process/stop_signal.h"

namespace swarm::agent {
namespace {

using Clock = std::chrono::steady_clock;

struct RobotFrame {
  int64_t step = -1;
  double stamp_s = 0.0;
  double left_rad = 0.0, right_rad = 0.0, imu_yaw_rad = 0.0;
  bool has_fix = false;
  Eigen::Vector2d fix = Eigen::Vector2d::Zero();
  double fix_sigma_m = 0.0;
  std::vector<swarm_msg_PeerSighting> sightings;
  bool velocity = false;  // velocity odometry instead of encoders
  estimation::VelocityOdometry velocity_odometry;
  bool has_imu = true;
  std::vector<swarm_msg_LandmarkSighting> landmarks;
};

RobotFrame FromMsg(const swarm_msg_SensorFrame& f) {
  RobotFrame frame;
  frame.step = f.step;
  frame.stamp_s = f.stamp_s;
  frame.left_rad = f.encoder_left_rad;
  frame.right_rad = f.encoder_right_rad;
  frame.imu_yaw_rad = f.imu_yaw_rad;
  frame.has_fix = f.has_peer_fix;
  frame.fix = Eigen::Vector2d(f.peer_fix_x_m, f.peer_fix_y_m);
  frame.fix_sigma_m = f.peer_fix_sigma_m;
  frame.sightings.assign(f.sightings._buffer, f.sightings._buffer + f.sightings._length);
  frame.velocity = f.odometry_kind == swarm_msg_ODOMETRY_VELOCITY;
  frame.velocity_odometry = {f.velocity_m_s, f.turn_rate_rad_s, f.velocity_interval_s};
  frame.has_imu = !f.no_imu;
  frame.landmarks.assign(f.landmark_sightings._buffer,
                         f.landmark_sightings._buffer + f.landmark_sightings._length);
  return frame;
}

int Run(const std::string& scenario_path, const std::string& run_id, const std::string& dds_config) {
  const config::ScenarioLoadResult loaded = config::LoadScenario(scenario_path);
  if (!loaded.scenario) {
    spdlog::error("{}", loaded.error);
    return kExitBadInput;
  }
  const config::Scenario& scenario = *loaded.scenario;
  const PipelineOptions options = PipelineOptionsFromScenario(scenario, AgentMode::kGreedyNaive);
  std::vector<Pose2> starts;
  std::vector<Eigen::Matrix3d> covariances;
  std::map<int, int> index_of;
  std::vector<int> ids;
  for (const config::Robot& robot : scenario.robot()) {
    index_of[robot.id()] = static_cast<int>(ids.size());
    ids.push_back(robot.id());
    starts.push_back(config::ToPose2(robot.start()));
    covariances.push_back(StartCovarianceFromScenario(scenario, robot));
  }
  // The surveyed landmarks join the joint state as robots that never move, with the survey's
  // covariance (the heading is unobserved and irrelevant: 1 rad): their sightings are then
  // range-bearing observations between two states, and the survey's error, shared by every
  // robot that sees the landmark, is carried with its true cross-correlations.
  std::map<int, int> landmark_index;
  for (const auto& [id, landmark] : options.landmarks) {
    landmark_index[id] = static_cast<int>(starts.size());
    starts.push_back(Pose2(landmark.position_m.x(), landmark.position_m.y(), 0.0));
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
    // A floor keeps an exactly surveyed landmark's block positive definite.
    covariance.topLeftCorner<2, 2>() = landmark.covariance + Eigen::Matrix2d::Identity() * 1e-12;
    covariances.push_back(covariance);
  }
  // The bias is carried by wheel-scale states (estimated when the agents estimate theirs,
  // else considered), so the white stand-in for it is dropped from Q: keeping both would
  // count the terrain's scale twice.
  const double wheel_scale_sigma = scenario.estimator().wheel_scale_sigma();
  estimation::MotionNoiseOptions motion_noise = options.motion_noise;
  if (wheel_scale_sigma > 0.0) motion_noise.scale_sigma = 0.0;
  // The agents' choice (kConsider unless the scenario estimates the scales).
  estimation::JointPoseEkf ekf(starts, covariances, wheel_scale_sigma, options.wheel_scale_states);
  const Eigen::Matrix2d sensor_covariance = PeerSensorCovarianceFromScenario(scenario);

  dds::Participant participant(dds::kDomainId, dds_config, run_id);
  std::vector<std::unique_ptr<dds::Topic<swarm_msg_SensorFrame>>> frame_topics;
  std::vector<std::unique_ptr<dds::Reader<swarm_msg_SensorFrame>>> frames;
  dds::Topic<swarm_msg_PoseEstimate> estimate_topic(participant);
  dds::Topic<swarm_msg_ProcessStatus> status_topic(participant);
  dds::Writer<swarm_msg_PoseEstimate> estimates(participant, estimate_topic);
  dds::Writer<swarm_msg_ProcessStatus> status(participant, status_topic);
  dds::Reader<swarm_msg_ProcessStatus> statuses(participant, status_topic);
  dds::WaitSet waitset(participant);
  for (const int id : ids) {
    frame_topics.push_back(std::make_unique<dds::Topic<swarm_msg_SensorFrame>>(participant, id));
    frames.push_back(std::make_unique<dds::Reader<swarm_msg_SensorFrame>>(participant, *frame_topics.back()));
    waitset.AttachReader(frames.back()->handle());
  }
  waitset.AttachReader(statuses.handle());
  // The world waits for one "agent ready" per robot: we stand in for all of them.
  for (const int id : ids) {
    dds::PublishStatus(status, swarm_msg_ROLE_AGENT, id, swarm_msg_STATE_READY, -1, 0.0);
  }

  std::map<int64_t, std::map<int, RobotFrame>> by_step;
  std::vector<double> last_left(ids.size(), 0.0), last_right(ids.size(), 0.0);
  std::vector<bool> encoders_seen(ids.size(), false);
  int64_t last_step = -1, final_step = -1;
  auto last_frame_time = Clock::now();
  int64_t fused = 0, gated = 0, rejected = 0;

  while (!StopRequested()) {
    waitset.Wait(std::chrono::milliseconds(100));
    for (const auto& reader : frames) {
      reader->TakeEach([&](const swarm_msg_SensorFrame& f) { by_step[f.step][f.robot_id] = FromMsg(f); });
    }
    statuses.TakeEach([&](const swarm_msg_ProcessStatus& s) {
      if (s.role == swarm_msg_ROLE_WORLD &&
          (s.state == swarm_msg_STATE_FINISHED || s.state == swarm_msg_STATE_FAILED)) {
        final_step = s.step;
      }
    });
    // A step is processed once every robot's frame of it is in: no loss, no latency.
    while (!by_step.empty() && by_step.begin()->second.size() == ids.size()) {
      const int64_t step = by_step.begin()->first;
      const auto& step_frames = by_step.begin()->second;
      std::vector<estimation::JointObservation> observations;
      for (const auto& [id, frame] : step_frames) {
        const int i = index_of.at(id);
        if (frame.velocity) {
          const estimation::VelocityOdometry& u = frame.velocity_odometry;
          if (!std::isfinite(u.v_mps) || !std::isfinite(u.w_radps) || !std::isfinite(u.dt_s) ||
              u.dt_s < 0.0) {
            ++rejected;
          } else if (u.dt_s > 0.0) {
            ekf.Predict(i, u, options.velocity_noise);
          }
        } else if (!std::isfinite(frame.left_rad) || !std::isfinite(frame.right_rad)) {
          ++rejected;  // hold robot i where it was rather than poison the joint state
        } else {
          if (!encoders_seen[static_cast<size_t>(i)]) {
            encoders_seen[static_cast<size_t>(i)] = true;
            last_left[static_cast<size_t>(i)] = frame.left_rad;
            last_right[static_cast<size_t>(i)] = frame.right_rad;
          }
          const estimation::WheelOdometry u{frame.left_rad - last_left[static_cast<size_t>(i)],
                                            frame.right_rad - last_right[static_cast<size_t>(i)]};
          last_left[static_cast<size_t>(i)] = frame.left_rad;
          last_right[static_cast<size_t>(i)] = frame.right_rad;
          ekf.Predict(i, estimation::PredictMotion(ekf.pose(i), u, options.geometry, motion_noise,
                                                   ekf.wheel_scale(i)));
        }
        if (frame.has_imu) {
          observations.push_back({estimation::JointObservation::Kind::kHeading, i, -1,
                                  Eigen::VectorXd::Constant(1, frame.imu_yaw_rad),
                                  Eigen::MatrixXd::Constant(1, 1, options.imu_sigma_rad * options.imu_sigma_rad)});
        }
        for (const swarm_msg_LandmarkSighting& sighting : frame.landmarks) {
          const auto landmark = landmark_index.find(sighting.landmark_id);
          if (landmark == landmark_index.end()) {
            ++rejected;  // not on the map
            continue;
          }
          observations.push_back({estimation::JointObservation::Kind::kRangeBearing, i,
                                  landmark->second,
                                  Eigen::Vector2d(sighting.range_m, sighting.bearing_rad),
                                  options.landmark_sensor_covariance});
        }
        if (frame.has_fix) {
          observations.push_back({estimation::JointObservation::Kind::kPositionFix, i, -1, frame.fix,
                                  Eigen::Matrix2d::Identity() * frame.fix_sigma_m * frame.fix_sigma_m});
        }
        for (const swarm_msg_PeerSighting& sighting : frame.sightings) {
          const auto target = index_of.find(sighting.target_id);
          if (target == index_of.end()) continue;
          observations.push_back({estimation::JointObservation::Kind::kRangeBearing, i, target->second,
                                  Eigen::Vector2d(sighting.range_m, sighting.bearing_rad),
                                  sensor_covariance});
        }
      }
      const estimation::CorrectionReport report = ekf.Correct(observations, options.gate_probability);
      fused += report.fused;
      gated += report.gated;
      rejected += report.rejected_invalid;
      for (const auto& [id, frame] : step_frames) {
        const int i = index_of.at(id);
        swarm_msg_PoseEstimate msg{};
        msg.robot_id = id;
        msg.step = step;
        msg.stamp_s = frame.stamp_s;
        const Pose2 pose = ekf.pose(i);
        msg.x_m = pose[kX];
        msg.y_m = pose[kY];
        msg.theta_rad = pose[kTheta];
        dds::CovarianceToMsg(ekf.covariance(i), msg.covariance);
        msg.fused_total = fused;
        msg.gated_total = gated;
        msg.rejected_total = rejected;
        estimates.Write(msg);
      }
      last_step = step;
      last_frame_time = Clock::now();
      by_step.erase(by_step.begin());
    }
    if (final_step >= 0 && last_step >= final_step) break;
    const double idle_s = std::chrono::duration<double>(Clock::now() - last_frame_time).count();
    if ((final_step >= 0 && idle_s > 3.0) || idle_s > 60.0) break;
  }
  estimates.WaitForAcks(std::chrono::seconds(5));
  for (const int id : ids) {
    dds::PublishStatus(status, swarm_msg_ROLE_AGENT, id, swarm_msg_STATE_FINISHED, last_step, 0.0);
  }
  status.WaitForAcks(std::chrono::seconds(2));
  spdlog::info("centralized: {} robots, done at step {}: fused {}, gated {}, rejected {}", ids.size(),
               last_step, fused, gated, rejected);
  return StopRequested() ? kExitInterrupted : kExitOk;
}

}  // namespace
}  // namespace swarm::agent

int main(int argc, char** argv) {
  std::string scenario, run_id = "default", dds_config;
  swarm::FlagSet flags("centralized", "Joint EKF over every robot: the centralized reference.");
  flags.Add("--scenario", &scenario, "scenario file (text protobuf)");
  flags.Add("--run-id", &run_id, "DDS partition of this run");
  flags.Add("--dds-config", &dds_config, "Cyclone DDS config file (empty: loopback)");
  if (const auto exit_code = flags.ParseOrExitCode(argc, argv)) return *exit_code;
  if (scenario.empty()) {
    std::fprintf(stderr, "centralized: --scenario is required\n");
    return swarm::kExitBadInput;
  }
  swarm::InstallStopSignalHandlers();
  try {
    return swarm::agent::Run(scenario, run_id, dds_config);
  } catch (const std::exception& error) {
    spdlog::error("centralized: {}", error.what());
    return swarm::kExitRuntimeError;
  }
}
