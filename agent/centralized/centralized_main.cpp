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
#include "common/config/mode.h"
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

RobotFrame FromFrameMsg(const swarm_msg_SensorFrame& f) {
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

// The DDS side: every robot's frames in, every robot's estimate and lifecycle out.
struct CentralizedIo {
  CentralizedIo(const std::vector<int>& ids, const std::string& run_id,
                const std::string& dds_config)
      : participant(dds::kDomainId, dds_config, run_id),
        estimate_topic(participant),
        status_topic(participant),
        estimates(participant, estimate_topic),
        status(participant, status_topic),
        statuses(participant, status_topic),
        waitset(participant) {
    for (const int id : ids) {
      frame_topics.push_back(std::make_unique<dds::Topic<swarm_msg_SensorFrame>>(participant, id));
      frames.push_back(
          std::make_unique<dds::Reader<swarm_msg_SensorFrame>>(participant, *frame_topics.back()));
      waitset.AttachReader(frames.back()->handle());
    }
    waitset.AttachReader(statuses.handle());
  }
  dds::Participant participant;
  std::vector<std::unique_ptr<dds::Topic<swarm_msg_SensorFrame>>> frame_topics;
  std::vector<std::unique_ptr<dds::Reader<swarm_msg_SensorFrame>>> frames;
  dds::Topic<swarm_msg_PoseEstimate> estimate_topic;
  dds::Topic<swarm_msg_ProcessStatus> status_topic;
  dds::Writer<swarm_msg_PoseEstimate> estimates;
  dds::Writer<swarm_msg_ProcessStatus> status;
  dds::Reader<swarm_msg_ProcessStatus> statuses;
  dds::WaitSet waitset;
};

// The joint filter and what it needs of the scenario, one step at a time.
class CentralizedFilter {
 public:
  explicit CentralizedFilter(const config::Scenario& scenario);

  const std::vector<int>& ids() const { return ids_; }
  // Every robot's frame of one step: predict each robot from its encoders, then one joint
  // correction with every heading, fix and range-bearing of the step; publishes the estimates.
  void Step(int64_t step, const std::map<int, RobotFrame>& frames,
            const dds::Writer<swarm_msg_PoseEstimate>& estimates);
  std::string Totals() const {
    return fmt::format("fused {}, gated {}, rejected {}", fused_, gated_, rejected_);
  }

 private:
  void Predict(int i, const RobotFrame& frame);
  void PredictFromEncoders(int i, const RobotFrame& frame);
  void Observe(int i, const RobotFrame& frame,
               std::vector<estimation::JointObservation>* observations);

  std::vector<int> ids_;
  std::map<int, int> index_of_;
  std::map<int, int> landmark_index_;  // landmark id -> its (never predicted) joint state
  PipelineOptions options_;
  estimation::MotionNoiseOptions motion_noise_;
  Eigen::Matrix2d sensor_covariance_;
  std::unique_ptr<estimation::JointPoseEkf> ekf_;
  std::vector<double> last_left_, last_right_;
  std::vector<bool> encoders_seen_;
  int64_t fused_ = 0, gated_ = 0, rejected_ = 0;
};

CentralizedFilter::CentralizedFilter(const config::Scenario& scenario)
    : options_(PipelineOptionsFromScenario(scenario, Mode::kCentralized)),
      motion_noise_(options_.motion_noise),
      sensor_covariance_(PeerSensorCovarianceFromScenario(scenario)) {
  std::vector<Pose2> starts;
  std::vector<Eigen::Matrix3d> covariances;
  for (const config::Robot& robot : scenario.robot()) {
    index_of_[robot.id()] = static_cast<int>(ids_.size());
    ids_.push_back(robot.id());
    starts.push_back(config::ToPose2(robot.start()));
    covariances.push_back(StartCovarianceFromScenario(scenario, robot));
  }
  // The surveyed landmarks join the joint state as robots that never move, with the survey's
  // covariance (the heading is unobserved and irrelevant: 1 rad): their sightings are then
  // range-bearing observations between two states, and the survey's error, shared by every
  // robot that sees the landmark, is carried with its true cross-correlations.
  for (const auto& [id, landmark] : options_.landmarks) {
    landmark_index_[id] = static_cast<int>(starts.size());
    starts.push_back(Pose2(landmark.position_m.x(), landmark.position_m.y(), 0.0));
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
    // A floor keeps an exactly surveyed landmark's block positive definite.
    covariance.topLeftCorner<2, 2>() = landmark.covariance + Eigen::Matrix2d::Identity() * 1e-12;
    covariances.push_back(covariance);
  }
  // The bias is carried by wheel-scale states (estimated when the agents' model estimates
  // theirs, else considered), so the white stand-in for it is dropped from Q: keeping both
  // would count the terrain's scale twice. Without states the stand-in is the estimator's,
  // whatever the agents' own Q holds.
  const double wheel_scale_sigma = scenario.centralized().wheel_scale_sigma();
  motion_noise_.scale_sigma = wheel_scale_sigma > 0.0 ? 0.0 : scenario.estimator().scale_sigma();
  const estimation::WheelScaleStates scale_states =
      scenario.estimator().wheel_scale_model() == config::Estimator::ESTIMATE
          ? estimation::WheelScaleStates::kEstimate
          : estimation::WheelScaleStates::kConsider;
  ekf_ = std::make_unique<estimation::JointPoseEkf>(starts, covariances, wheel_scale_sigma,
                                                    scale_states);
  last_left_.assign(ids_.size(), 0.0);
  last_right_.assign(ids_.size(), 0.0);
  encoders_seen_.assign(ids_.size(), false);
}

void CentralizedFilter::Predict(int i, const RobotFrame& frame) {
  if (!frame.velocity) {
    PredictFromEncoders(i, frame);
    return;
  }
  const estimation::VelocityOdometry& u = frame.velocity_odometry;
  if (!std::isfinite(u.v_mps) || !std::isfinite(u.w_radps) || !std::isfinite(u.dt_s) ||
      u.dt_s < 0.0) {
    ++rejected_;  // hold robot i where it was rather than poison the joint state
  } else if (u.dt_s > 0.0) {
    ekf_->Predict(i, u, options_.velocity_noise);
  }
}

void CentralizedFilter::PredictFromEncoders(int i, const RobotFrame& frame) {
  const auto k = static_cast<size_t>(i);
  if (!std::isfinite(frame.left_rad) || !std::isfinite(frame.right_rad)) {
    ++rejected_;  // hold robot i where it was rather than poison the joint state
    return;
  }
  if (!encoders_seen_[k]) {
    encoders_seen_[k] = true;
    last_left_[k] = frame.left_rad;
    last_right_[k] = frame.right_rad;
  }
  const estimation::WheelOdometry u{frame.left_rad - last_left_[k],
                                    frame.right_rad - last_right_[k]};
  last_left_[k] = frame.left_rad;
  last_right_[k] = frame.right_rad;
  ekf_->Predict(i, estimation::PredictMotion(ekf_->pose(i), u, options_.geometry, motion_noise_,
                                             ekf_->wheel_scale(i)));
}

void CentralizedFilter::Observe(int i, const RobotFrame& frame,
                                std::vector<estimation::JointObservation>* observations) {
  using Kind = estimation::JointObservation::Kind;
  if (frame.has_imu) {
    observations->push_back(
        {Kind::kHeading, i, -1, Eigen::VectorXd::Constant(1, frame.imu_yaw_rad),
         Eigen::MatrixXd::Constant(1, 1, options_.imu_sigma_rad * options_.imu_sigma_rad)});
  }
  for (const swarm_msg_LandmarkSighting& sighting : frame.landmarks) {
    const auto landmark = landmark_index_.find(sighting.landmark_id);
    if (landmark == landmark_index_.end()) {
      ++rejected_;  // not on the map
      continue;
    }
    observations->push_back({Kind::kRangeBearing, i, landmark->second,
                             Eigen::Vector2d(sighting.range_m, sighting.bearing_rad),
                             options_.landmark_sensor_covariance});
  }
  if (frame.has_fix) {
    observations->push_back({Kind::kPositionFix, i, -1, frame.fix,
                             Eigen::Matrix2d::Identity() * frame.fix_sigma_m * frame.fix_sigma_m});
  }
  for (const swarm_msg_PeerSighting& sighting : frame.sightings) {
    const auto target = index_of_.find(sighting.target_id);
    if (target == index_of_.end()) continue;
    observations->push_back({Kind::kRangeBearing, i, target->second,
                             Eigen::Vector2d(sighting.range_m, sighting.bearing_rad),
                             sensor_covariance_});
  }
}

void CentralizedFilter::Step(int64_t step, const std::map<int, RobotFrame>& frames,
                             const dds::Writer<swarm_msg_PoseEstimate>& estimates) {
  std::vector<estimation::JointObservation> observations;
  for (const auto& [id, frame] : frames) {
    const int i = index_of_.at(id);
    Predict(i, frame);
    Observe(i, frame, &observations);
  }
  const estimation::CorrectionReport report = ekf_->Correct(observations, options_.gate_probability);
  fused_ += report.fused;
  gated_ += report.gated;
  rejected_ += report.rejected_invalid;
  for (const auto& [id, frame] : frames) {
    const int i = index_of_.at(id);
    swarm_msg_PoseEstimate msg{};
    msg.robot_id = id;
    msg.step = step;
    msg.stamp_s = frame.stamp_s;
    const Pose2 pose = ekf_->pose(i);
    msg.x_m = pose[kX];
    msg.y_m = pose[kY];
    msg.theta_rad = pose[kTheta];
    dds::CovarianceToMsg(ekf_->covariance(i), msg.covariance);
    msg.fused_total = fused_;
    msg.gated_total = gated_;
    msg.rejected_total = rejected_;
    estimates.Write(msg);
  }
}

// Steps the filter until the world's last step, a long silence or a signal; returns the
// last step processed.
int64_t RunLoop(CentralizedIo& io, CentralizedFilter& filter) {
  std::map<int64_t, std::map<int, RobotFrame>> by_step;
  int64_t last_step = -1, final_step = -1;
  auto last_frame_time = Clock::now();
  while (!StopRequested()) {
    io.waitset.Wait(std::chrono::milliseconds(100));
    for (const auto& reader : io.frames) {
      reader->TakeEach([&](const swarm_msg_SensorFrame& f) {
        by_step[f.step][f.robot_id] = FromFrameMsg(f);
      });
    }
    io.statuses.TakeEach([&](const swarm_msg_ProcessStatus& s) {
      if (s.role == swarm_msg_ROLE_WORLD &&
          (s.state == swarm_msg_STATE_FINISHED || s.state == swarm_msg_STATE_FAILED)) {
        final_step = s.step;
      }
    });
    // A step is processed once every robot's frame of it is in: no loss, no latency.
    while (!by_step.empty() && by_step.begin()->second.size() == filter.ids().size()) {
      filter.Step(by_step.begin()->first, by_step.begin()->second, io.estimates);
      last_step = by_step.begin()->first;
      last_frame_time = Clock::now();
      by_step.erase(by_step.begin());
    }
    if (final_step >= 0 && last_step >= final_step) break;
    const double idle_s = std::chrono::duration<double>(Clock::now() - last_frame_time).count();
    if ((final_step >= 0 && idle_s > 3.0) || idle_s > 60.0) break;
  }
  return last_step;
}

int Run(const std::string& scenario_path, const std::string& run_id, const std::string& dds_config) {
  const config::ScenarioLoadResult loaded = config::LoadScenario(scenario_path);
  if (!loaded.scenario) {
    spdlog::error("{}", loaded.error);
    return kExitBadInput;
  }
  CentralizedFilter filter(*loaded.scenario);
  CentralizedIo io(filter.ids(), run_id, dds_config);
  // The world waits for one "agent ready" per robot: we stand in for all of them.
  for (const int id : filter.ids()) {
    dds::PublishStatus(io.status, swarm_msg_ROLE_AGENT, id, swarm_msg_STATE_READY, -1, 0.0);
  }
  const int64_t last_step = RunLoop(io, filter);
  io.estimates.WaitForAcks(std::chrono::seconds(5));
  for (const int id : filter.ids()) {
    dds::PublishStatus(io.status, swarm_msg_ROLE_AGENT, id, swarm_msg_STATE_FINISHED, last_step,
                       0.0);
  }
  io.status.WaitForAcks(std::chrono::seconds(2));
  spdlog::info("centralized: {} robots, done at step {}: {}", filter.ids().size(), last_step,
               filter.Totals());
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
