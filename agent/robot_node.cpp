#include "agent/robot_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "agent/agent_messages.h"
#include "agent/frame_screen.h"
#include "agent/peer_book.h"
#include "agent/pipeline/agent_pipeline.h"
#include "agent/scenario_options.h"
#include "common/config/pose_conversion.h"
#include "common/config/scenario_loader.h"
#include "common/dds/lifecycle.h"
#include "common/dds/sample_helpers.h"
#include "common/dds/topics.h"
#include "common/dds/waitset.h"
#include "common/process/exit_codes.h"
#include "common/process/sd_notify.h"
#include "common/process/stop_signal.h"

namespace swarm::agent {
namespace {

using Clock = std::chrono::steady_clock;

const char* BasisName(EstimateBasis basis) {
  switch (basis) {
    case EstimateBasis::kFiltered: return "filtered";
    case EstimateBasis::kDeadReckoned: return "dead reckoning";
    case EstimateBasis::kHeld: return "holding";
  }
  return "?";
}

// The DDS side of a robot's agent: what it reads and writes.
struct RobotIo {
  RobotIo(const RobotNodeOptions& options)
      : participant(dds::kDomainId, options.dds_config, options.run_id),
        frame_topic(participant, options.robot_id),
        estimate_topic(participant),
        map_topic(participant),
        status_topic(participant),
        detection_topic(participant),
        frames(participant, frame_topic),
        peer_estimates(participant, estimate_topic),
        detections(participant, detection_topic),
        estimates(participant, estimate_topic),
        detections_out(participant, detection_topic),
        maps(participant, map_topic),
        status(participant, status_topic),
        waitset(participant) {
    waitset.AttachReader(frames.handle());
    waitset.AttachReader(peer_estimates.handle());
    waitset.AttachReader(detections.handle());
  }
  dds::Participant participant;
  dds::Topic<swarm_msg_SensorFrame> frame_topic;
  dds::Topic<swarm_msg_PoseEstimate> estimate_topic;
  dds::Topic<swarm_msg_OccupancyMap> map_topic;
  dds::Topic<swarm_msg_ProcessStatus> status_topic;
  dds::Topic<swarm_msg_PeerDetection> detection_topic;
  dds::Reader<swarm_msg_SensorFrame> frames;
  dds::Reader<swarm_msg_PoseEstimate> peer_estimates;
  dds::Reader<swarm_msg_PeerDetection> detections;
  dds::Writer<swarm_msg_PoseEstimate> estimates;
  dds::Writer<swarm_msg_PeerDetection> detections_out;
  dds::Writer<swarm_msg_OccupancyMap> maps;
  dds::Writer<swarm_msg_ProcessStatus> status;
  dds::WaitSet waitset;
};

}  // namespace

int RunRobotNode(const RobotNodeOptions& options) {
  config::Scenario scenario;
  config::Robot own_robot;
  if (const std::string error =
          LoadAgentScenario(options.scenario_path, options.robot_id, &scenario, &own_robot);
      !error.empty()) {
    spdlog::error("{}", error);
    return kExitBadInput;
  }
  const config::Robot* const me = &own_robot;
  const int id = options.robot_id;
  const Pose2 start = config::ToPose2(me->start());
  const PipelineOptions pipeline_options = PipelineOptionsFromScenario(scenario, options.mode);
  AgentPipeline pipeline(pipeline_options, start, StartCovarianceFromScenario(scenario, *me));
  DeadReckoningOptions reckoning;
  reckoning.step_s = pipeline_options.step_s;
  reckoning.geometry = pipeline_options.geometry;
  reckoning.motion_noise = pipeline_options.motion_noise;
  reckoning.rate_sigma_rad_s = options.rate_sigma_rad_s;

  SdNotifier notifier = SdNotifier::FromEnvironment();
  if (!notifier.error().empty()) spdlog::warn("agent {}: systemd notify: {}", id, notifier.error());

  RobotIo io(options);
  const bool greedy =
      options.mode == AgentMode::kGreedyNaive || options.mode == AgentMode::kGreedyCi;
  const config::PeerSensor& peer_sensor = scenario.sensors().peer_sensor();
  const Eigen::Matrix2d sensor_covariance = PeerSensorCovarianceFromScenario(scenario);
  const std::vector<int> robot_ids = RobotIdsFromScenario(scenario);
  PeerBook peers(id, robot_ids, pipeline_options.history_steps + 2);
  int64_t rejected_peer_samples = 0;

  const auto wall_start = Clock::now();
  const auto now_s = [&] {
    return std::chrono::duration<double>(Clock::now() - wall_start).count();
  };
  const double period_s = pipeline_options.step_s;
  StallMonitor stall(options.stall, now_s());
  FrameScreen screen(id);
  EncoderTracker encoders;
  WheelRates rates;
  int64_t last_step = -1;
  double last_stamp_s = 0.0;
  double last_frame_wall_s = now_s();
  const double map_period_s = scenario.mapper().publish_period_s();
  double next_map_s = -1.0;  // first accepted frame's stamp + period
  int64_t stall_estimates = 0;

  dds::PublishStatus(io.status, swarm_msg_ROLE_AGENT, id, swarm_msg_STATE_READY, -1, 0.0);
  notifier.Ready();
  spdlog::info("agent {} ready (robot mode): mode {}, run {}, start ({:.3f}, {:.3f}, {:.3f}), "
               "stall after {:.2f} s: {}, systemd notify {}{}",
               id, AgentModeName(options.mode), options.run_id, start[kX], start[kY],
               start[kTheta], options.stall.stall_after_s,
               options.stall.policy == StallPolicy::kPredict
                   ? fmt::format("predict (dead reckoning up to {:.1f} s)", options.stall.max_predict_s)
                   : std::string("hold"),
               notifier.enabled() ? "on" : "off",
               notifier.watchdog_interval().count() > 0
                   ? fmt::format(", watchdog {:.1f} s",
                                 1e-6 * static_cast<double>(notifier.watchdog_interval().count()))
                   : std::string());

  const auto publish_step = [&](const OwnedSensorFrame& frame) {
    // Our sightings of this step: published with our estimate now, fused by us when the seen
    // peers' estimates of this step arrive.
    std::vector<OwnSighting> own_sightings;
    std::vector<int32_t> detected_ids;
    for (uint32_t i = 0; i < frame.sample.sightings._length; ++i) {
      const swarm_msg_PeerSighting& sighting = frame.sample.sightings._buffer[i];
      if (!std::isfinite(sighting.range_m) || !std::isfinite(sighting.bearing_rad)) continue;
      own_sightings.push_back(
          {sighting.target_id, Eigen::Vector2d(sighting.range_m, sighting.bearing_rad)});
      detected_ids.push_back(sighting.target_id);
      io.detections_out.Write(ToDetectionMsg(id, sighting, frame.sample.step,
                                             frame.sample.stamp_s, peer_sensor, pipeline));
    }
    io.estimates.Write(
        ToEstimateMsg(id, frame.sample.step, frame.sample.stamp_s, pipeline, detected_ids));
    peers.AddOwnSightings(frame.sample.step, std::move(own_sightings));
    if (next_map_s < 0.0) next_map_s = frame.sample.stamp_s + map_period_s;
    if (frame.sample.stamp_s >= next_map_s) {
      PublishMap(io.maps, id, frame.sample.step, pipeline.grid());
      next_map_s += map_period_s;
    }
  };

  const auto process = [&](const OwnedSensorFrame& frame, double now) {
    const FrameScreen::Verdict verdict = screen.Check(frame.sample);
    if (!verdict.accepted()) {
      // One line per reason: a faulty driver repeats its fault at 30 Hz.
      if (screen.rejected(verdict.rejection) == 1) {
        spdlog::warn("agent {}: refused a sensor frame: {} (step {}, last {}); further ones are "
                     "only counted", id, FrameRejectionName(verdict.rejection), frame.sample.step,
                     last_step);
      }
      return;
    }
    if (const auto event = stall.OnFrame(now)) {
      spdlog::info("agent {}: sensor stream resumed after a {:.2f} s gap (step {} -> {}, {} "
                   "frames missing); the filter takes the encoders' travel over the gap",
                   id, event->gap_s, last_step, frame.sample.step,
                   last_step >= 0 ? frame.sample.step - last_step - 1 : 0);
      notifier.Notify("STATUS=running");
    }
    if (!verdict.scan_usable && screen.unusable_scans() == 1) {
      spdlog::warn("agent {}: LiDAR scan with NaN ranges at step {}: not mapped (further ones "
                   "are only counted)", id, frame.sample.step);
    }
    StepInput input = ToStepInput(frame.sample, encoders);
    if (!verdict.scan_usable) input.scan.ranges_m.clear();
    const double dt_s = frame.sample.stamp_s - last_stamp_s;
    if (last_step >= 0 && dt_s > 0.0) {
      rates = {input.odometry.left_rad / dt_s, input.odometry.right_rad / dt_s};
    }
    if (greedy && last_step >= 0) {
      // No virtual channel on a robot: a peer message counts from its arrival; one that
      // arrives after its step is replayed at its stamp by the pipeline (within its history).
      input.peer_groups = peers.TakeReleased(std::numeric_limits<double>::infinity(), last_step,
                                             sensor_covariance);
    }
    input.peer_positions_m = peers.LatestPositions();
    pipeline.Process(input);
    last_step = frame.sample.step;
    last_stamp_s = frame.sample.stamp_s;
    last_frame_wall_s = now;
    publish_step(frame);
  };

  // While stalled: the estimate at the wall clock's now, at the steady tick rate.
  const auto publish_stalled = [&](double now) {
    const double span_s = stall.PredictSpan(now);
    const ReckonedPose reckoned =
        span_s > 0.0 ? DeadReckon(pipeline.pose(), pipeline.covariance(), rates, span_s, reckoning)
                     : ReckonedPose{pipeline.pose(), pipeline.covariance()};
    static const std::vector<int32_t> kNoDetections;  // nothing is sensed during a stall
    swarm_msg_PoseEstimate msg = ToEstimateMsg(
        id, last_step, last_stamp_s + (now - last_frame_wall_s), pipeline, kNoDetections);
    msg.x_m = reckoned.pose[kX];
    msg.y_m = reckoned.pose[kY];
    msg.theta_rad = reckoned.pose[kTheta];
    dds::CovarianceToMsg(reckoned.covariance, msg.covariance);
    io.estimates.Write(msg);
    ++stall_estimates;
  };

  double next_tick_s = now_s() + period_s;
  std::vector<OwnedSensorFrame> batch;
  while (!StopRequested()) {
    const double wait_s = std::clamp(next_tick_s - now_s(), 0.0, period_s);
    io.waitset.Wait(std::chrono::microseconds(static_cast<int64_t>(wait_s * 1e6)));
    const double now = now_s();

    if (greedy) {
      io.peer_estimates.TakeEach([&](const swarm_msg_PoseEstimate& peer) {
        if (peer.robot_id == id) return;
        if (auto estimate = FromEstimateMsg(peer)) {
          peers.AddEstimate(*estimate);
        } else {
          ++rejected_peer_samples;
        }
      });
      io.detections.TakeEach([&](const swarm_msg_PeerDetection& detection) {
        if (detection.target_id != id) return;
        if (auto of_us = FromDetectionMsg(detection)) {
          peers.AddDetection(*of_us);
        } else {
          ++rejected_peer_samples;
        }
      });
    } else {
      io.peer_estimates.TakeEach([](const swarm_msg_PoseEstimate&) {});
      io.detections.TakeEach([](const swarm_msg_PeerDetection&) {});
    }

    // The stall is judged before this wake-up's frames, so a frame that ends a long silence
    // reports the stall and then the resume, in that order.
    if (const auto event = stall.OnTick(now)) {
      spdlog::warn("agent {}: sensor stream stalled: no frame for {:.2f} s after step {}; {}, "
                   "publishing every {:.0f} ms", id, event->gap_s, last_step,
                   options.stall.policy == StallPolicy::kPredict
                       ? fmt::format("dead reckoning from the last wheel rates ({:.2f}, {:.2f} "
                                     "rad/s) for up to {:.1f} s, then holding",
                                     rates.left_rad_s, rates.right_rad_s,
                                     options.stall.max_predict_s)
                       : std::string("holding the last estimate"),
                   period_s * 1e3);
      notifier.Notify("STATUS=sensor stream stalled");
    }

    batch.clear();
    io.frames.TakeEach([&](const swarm_msg_SensorFrame& frame) { batch.push_back(Own(frame)); });
    // Reordering within one wake-up is harmless; across wake-ups an older frame is refused.
    std::stable_sort(batch.begin(), batch.end(), [](const auto& a, const auto& b) {
      return a.sample.step < b.sample.step;
    });
    for (const OwnedSensorFrame& frame : batch) process(frame, now);

    if (now >= next_tick_s) {
      if (stall.stalled()) publish_stalled(now);
      notifier.KeepAlive(Clock::now());
      next_tick_s += period_s;
      // After a long pause (a suspended process) restart the grid instead of bursting.
      if (next_tick_s <= now) next_tick_s = now + period_s;
    }
  }

  notifier.Stopping();
  const double now = now_s();
  spdlog::info("agent {}: stop signal {} received; publishing the final map", id,
               StopSignalNumber());
  PublishMap(io.maps, id, last_step, pipeline.grid());
  dds::PublishStatus(io.status, swarm_msg_ROLE_AGENT, id, swarm_msg_STATE_FINISHED, last_step,
                     last_stamp_s);
  io.maps.WaitForAcks(std::chrono::seconds(2));
  io.estimates.WaitForAcks(std::chrono::seconds(2));
  io.status.WaitForAcks(std::chrono::seconds(2));
  const StepTotals& totals = pipeline.totals();
  spdlog::info(
      "agent {} done (robot mode) at step {}: frames accepted {}, refused {} (duplicate {}, out "
      "of order {}, non-finite {}, stamp not increasing {}, wrong robot {}), unmapped NaN scans "
      "{}; stalls {} (longest gap {:.2f} s, {} estimates published while stalled, now {}); "
      "fused {} (peer {}), gated {} (peer {}), rejected {} (+{} peer samples); final pose "
      "({:.3f}, {:.3f}, {:.3f}), covariance trace {:.3g}",
      id, last_step, screen.accepted(), screen.rejected_total(),
      screen.rejected(FrameRejection::kDuplicate), screen.rejected(FrameRejection::kOutOfOrder),
      screen.rejected(FrameRejection::kNonFinite),
      screen.rejected(FrameRejection::kStampNotIncreasing),
      screen.rejected(FrameRejection::kWrongRobot), screen.unusable_scans(), stall.stalls(),
      std::max(stall.longest_gap_s(), stall.SinceLastFrame(now)), stall_estimates,
      BasisName(stall.Basis(now)), totals.fused, totals.peer_fused, totals.gated,
      totals.peer_gated, totals.rejected, rejected_peer_samples, pipeline.pose()[kX],
      pipeline.pose()[kY], pipeline.pose()[kTheta], pipeline.covariance().trace());
  return kExitOk;
}

}  // namespace swarm::agent
