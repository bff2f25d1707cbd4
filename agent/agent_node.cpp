#include "agent/agent_node.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <optional>
#include <thread>

#include "agent/agent_messages.h"
#include "agent/comms/virtual_channel.h"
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
#include "common/process/stop_signal.h"

namespace swarm::agent {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

int RunAgentNode(const AgentNodeOptions& options) {
  config::Scenario scenario;
  config::Robot own_robot;
  if (const std::string error =
          LoadAgentScenario(options.scenario_path, options.robot_id, &scenario, &own_robot);
      !error.empty()) {
    spdlog::error("{}", error);
    return kExitBadInput;
  }
  const config::Robot* const me = &own_robot;

  // The paper's one-time initial pose capture: the agent starts where the scenario puts it.
  const Pose2 start = config::ToPose2(me->start());
  const PipelineOptions pipeline_options = PipelineOptionsFromScenario(scenario, options.mode);
  AgentPipeline pipeline(pipeline_options, start, StartCovarianceFromScenario(scenario, *me));

  dds::Participant participant(dds::kDomainId, options.dds_config, options.run_id);
  dds::Topic<swarm_msg_SensorFrame> frame_topic(participant, options.robot_id);
  dds::Topic<swarm_msg_PoseEstimate> estimate_topic(participant);
  dds::Topic<swarm_msg_OccupancyMap> map_topic(participant);
  dds::Topic<swarm_msg_ProcessStatus> status_topic(participant);
  dds::Topic<swarm_msg_PeerDetection> detection_topic(participant);
  dds::Topic<swarm_msg_CommsStats> comms_topic(participant);
  dds::Writer<swarm_msg_CommsStats> comms_out(participant, comms_topic);
  dds::Reader<swarm_msg_SensorFrame> frames(participant, frame_topic);
  dds::Reader<swarm_msg_PeerDetection> detections(participant, detection_topic);
  dds::Writer<swarm_msg_PeerDetection> detections_out(participant, detection_topic);
  dds::Reader<swarm_msg_PoseEstimate> peer_estimates(participant, estimate_topic);
  dds::Reader<swarm_msg_ProcessStatus> statuses(participant, status_topic);
  dds::Writer<swarm_msg_PoseEstimate> estimates(participant, estimate_topic);
  dds::Writer<swarm_msg_OccupancyMap> maps(participant, map_topic);
  dds::Writer<swarm_msg_ProcessStatus> status(participant, status_topic);
  dds::WaitSet waitset(participant);
  waitset.AttachReader(frames.handle());
  waitset.AttachReader(statuses.handle());
  waitset.AttachReader(peer_estimates.handle());
  waitset.AttachReader(detections.handle());
  int64_t rejected_peer_samples = 0;

  // Volatile topics reach only readers already matched, on both sides: a reader that has not
  // yet matched a writer drops what it sends and does not get it back later. READY waits until
  // our estimates have every reader they will have (the other agents, the world, the monitor),
  // our detections every peer's (the monitor's recording reader is not waited for: a missed
  // step-0 detection only changes the drawing) and our own readers have every writer (the
  // world's frames, each peer's estimates and detections), so step 0 is heard by all and a
  // lockstep run is the same every time. Bounded: a peer that never comes is the lockstep
  // stall rule's business. Our own reader and writer of a topic match each other too (one
  // participant), so each count holds one more than the others.
  {
    const int peer_count = scenario.robot_size() - 1;
    const auto give_up = Clock::now() + std::chrono::duration<double>(scenario.timing().startup_timeout_s());
    const int estimate_readers = peer_count + 3;  // the peers, the world, the monitor, us
    const int peer_writers = peer_count + 1;      // the peers and us
    const auto all_matched = [&] {
      return estimates.MatchedReaders() >= estimate_readers &&
             detections_out.MatchedReaders() >= peer_writers && frames.MatchedWriters() >= 1 &&
             peer_estimates.MatchedWriters() >= peer_writers &&
             detections.MatchedWriters() >= peer_writers;
    };
    while (!StopRequested() && Clock::now() < give_up && !all_matched()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!all_matched()) {
      spdlog::warn("agent {}: not every peer or the world matched at start (estimate readers {} "
                   "of {}, frame writers {} of 1, peer estimate writers {} of {}); going on",
                   options.robot_id, estimates.MatchedReaders(), estimate_readers,
                   frames.MatchedWriters(), peer_estimates.MatchedWriters(), peer_writers);
    }
  }

  dds::PublishStatus(status, swarm_msg_ROLE_AGENT, options.robot_id, swarm_msg_STATE_READY, -1,
                     0.0);
  spdlog::info("agent {} ready: mode {}, run {}, start ({:.3f}, {:.3f}, {:.3f})",
               options.robot_id, AgentModeName(options.mode), options.run_id, start[kX],
               start[kY], start[kTheta]);

  const double map_period_s = scenario.mapper().publish_period_s();
  double next_map_s = map_period_s;
  int64_t last_step = -1;
  double last_stamp_s = 0.0;
  int64_t final_step = -1;  // known once the world reports it finished
  EncoderTracker encoders;
  auto last_frame_time = Clock::now();
  int exit_code = kExitOk;

  const bool greedy = options.mode == AgentMode::kGreedyNaive || options.mode == AgentMode::kGreedyCi;
  const bool lockstep = scenario.timing().pacing() == config::Timing::LOCKSTEP;
  const double stall_timeout_s = scenario.timing().stall_timeout_s();
  const config::PeerSensor& peer_sensor = scenario.sensors().peer_sensor();
  const Eigen::Matrix2d sensor_covariance = PeerSensorCovarianceFromScenario(scenario);
  const std::vector<int> robot_ids = RobotIdsFromScenario(scenario);
  PeerBook peers(options.robot_id, robot_ids, pipeline_options.history_steps + 2);
  comms::VirtualChannel channel(options.robot_id, CommsOptionsFromScenario(scenario));
  std::deque<OwnedSensorFrame> pending_frames;
  auto waiting_since = Clock::time_point::max();

  // Every peer message passes the virtual channel, which says whether and when we may use it;
  // the lockstep rule still sees every arrival.
  const auto take_peer_messages = [&] {
    peer_estimates.TakeEach([&](const swarm_msg_PoseEstimate& peer) {
      if (peer.robot_id == options.robot_id || !peers.known(peer.robot_id)) return;
      if (auto estimate = FromEstimateMsg(peer)) {
        const auto verdict =
            channel.Admit(peer.robot_id, comms::MessageKind::kEstimate, peer.stamp_s);
        peers.AddEstimate(*estimate, verdict.delivered ? verdict.release_s : -1.0);
      } else {
        ++rejected_peer_samples;
      }
    });
    detections.TakeEach([&](const swarm_msg_PeerDetection& detection) {
      if (detection.target_id != options.robot_id || !peers.known(detection.detector_id)) return;
      if (auto of_us = FromDetectionMsg(detection)) {
        const auto verdict =
            channel.Admit(detection.detector_id, comms::MessageKind::kDetection, detection.stamp_s);
        peers.AddDetection(*of_us, verdict.delivered ? verdict.release_s : -1.0);
      } else {
        ++rejected_peer_samples;
      }
    });
  };
  const auto take_statuses = [&] {
    statuses.TakeEach([&](const swarm_msg_ProcessStatus& s) {
      if (s.role == swarm_msg_ROLE_WORLD &&
          (s.state == swarm_msg_STATE_FINISHED || s.state == swarm_msg_STATE_FAILED)) {
        final_step = s.step;
      }
      if (s.role == swarm_msg_ROLE_AGENT && s.robot_id != options.robot_id &&
          (s.state == swarm_msg_STATE_FINISHED || s.state == swarm_msg_STATE_FAILED)) {
        peers.MarkGone(s.robot_id);
      }
    });
  };

  while (true) {
    if (StopRequested()) {
      exit_code = kExitInterrupted;
      break;
    }
    waitset.Wait(std::chrono::milliseconds(pending_frames.empty() ? 100 : 5));
    take_peer_messages();
    frames.TakeEach([&](const swarm_msg_SensorFrame& frame) {
      if (frame.robot_id == options.robot_id) pending_frames.push_back(Own(frame));
    });
    take_statuses();

    while (!pending_frames.empty()) {
      const OwnedSensorFrame& frame = pending_frames.front();
      if (frame.sample.step <= last_step) {
        spdlog::warn("agent {}: dropped out-of-order frame {} (last {})", options.robot_id,
                     frame.sample.step, last_step);
        pending_frames.pop_front();
        continue;
      }
      // Lockstep: the previous step's peer messages are in (or a peer is declared gone), so
      // every run fuses the same measurements.
      if (greedy && lockstep && last_step >= 0) {
        std::vector<int> missing;
        if (!peers.Complete(last_step, &missing)) {
          if (waiting_since == Clock::time_point::max()) waiting_since = Clock::now();
          if (std::chrono::duration<double>(Clock::now() - waiting_since).count() < stall_timeout_s) {
            break;
          }
          for (const int peer : missing) {
            spdlog::warn("agent {}: peer {} silent for step {}; going on without it",
                         options.robot_id, peer, last_step);
            peers.MarkGone(peer);
          }
        }
      }
      waiting_since = Clock::time_point::max();

      StepInput input = ToStepInput(frame.sample, encoders);
      if (greedy && last_step >= 0) {
        // A message is usable from the first step processed at or after its arrival time.
        input.peer_groups = peers.TakeReleased(frame.sample.stamp_s + 1e-9, last_step,
                                               sensor_covariance);
      }
      input.peer_positions_m = peers.LatestPositions();
      for (const LateFate& fate : pipeline.Process(input)) {
        if (fate.fused) {
          channel.CountLateFused(fate.peer_id);
        } else {
          channel.CountTooOld(fate.peer_id);
        }
      }
      last_step = frame.sample.step;
      last_stamp_s = frame.sample.stamp_s;
      last_frame_time = Clock::now();

      // Our sightings of this step: published with our estimate now, fused by us when the
      // seen peers' estimates of this step reach us.
      std::vector<OwnSighting> own_sightings;
      std::vector<int32_t> detected_ids;
      for (uint32_t i = 0; i < frame.sample.sightings._length; ++i) {
        const swarm_msg_PeerSighting& sighting = frame.sample.sightings._buffer[i];
        if (!std::isfinite(sighting.range_m) || !std::isfinite(sighting.bearing_rad)) continue;
        own_sightings.push_back({sighting.target_id,
                                      Eigen::Vector2d(sighting.range_m, sighting.bearing_rad)});
        detected_ids.push_back(sighting.target_id);
        detections_out.Write(ToDetectionMsg(options.robot_id, sighting, frame.sample.step,
                                            frame.sample.stamp_s, peer_sensor, pipeline));
      }
      estimates.Write(
          ToEstimateMsg(options.robot_id, frame.sample.step, frame.sample.stamp_s, pipeline, detected_ids));
      peers.AddOwnSightings(frame.sample.step, std::move(own_sightings));
      if (frame.sample.stamp_s >= next_map_s) {
        PublishMap(maps, options.robot_id, frame.sample.step, pipeline.grid());
        PublishCommsStats(comms_out, options.robot_id, frame.sample.step, channel,
                          pipeline.totals());
        next_map_s += map_period_s;
      }
      pending_frames.pop_front();
    }

    if (final_step >= 0 && last_step >= final_step) break;
    const double idle_s = std::chrono::duration<double>(Clock::now() - last_frame_time).count();
    if (final_step >= 0 && idle_s > stall_timeout_s + 2.0) break;  // the world ended first
    if (idle_s > options.idle_timeout_s) {
      spdlog::error("agent {}: no sensor frame for {:.0f} s (is the world running in run '{}'?)",
                    options.robot_id, idle_s, options.run_id);
      exit_code = kExitTimeout;
      break;
    }
  }

  // Lockstep: the peers' messages of the last step are not fused, but they are counted, so
  // wait for them as for any step's (bounded alike); otherwise the final counters would depend
  // on which of them beat our exit.
  if (greedy && lockstep && exit_code == kExitOk && last_step >= 0) {
    const auto drain_since = Clock::now();
    while (true) {
      // Goodbyes first: a peer says goodbye only once its messages have reached us, so taking
      // them after its goodbye still counts its last ones (the other order could mark it gone
      // with its last estimate still unread).
      take_statuses();
      take_peer_messages();
      if (peers.Complete(last_step) ||
          std::chrono::duration<double>(Clock::now() - drain_since).count() >= stall_timeout_s) {
        break;
      }
      waitset.Wait(std::chrono::milliseconds(5));
    }
  }

  // The final map and estimates must reach the monitor before the goodbye does: the monitor
  // takes the goodbye as "nothing more from this agent".
  PublishMap(maps, options.robot_id, last_step, pipeline.grid());
  PublishCommsStats(comms_out, options.robot_id, last_step, channel, pipeline.totals());
  maps.WaitForAcks(std::chrono::seconds(5));
  comms_out.WaitForAcks(std::chrono::seconds(2));
  estimates.WaitForAcks(std::chrono::seconds(5));
  detections_out.WaitForAcks(std::chrono::seconds(5));
  dds::PublishStatus(status, swarm_msg_ROLE_AGENT, options.robot_id,
                     exit_code == kExitOk ? swarm_msg_STATE_FINISHED : swarm_msg_STATE_FAILED,
                     last_step, last_stamp_s);
  status.WaitForAcks(std::chrono::seconds(2));
  const StepTotals& totals = pipeline.totals();
  spdlog::info("agent {} done at step {}: fused {} (peer {}), gated {} (peer {}), rejected {} "
               "(+{} peer samples), scans mapped {} / skipped {}",
               options.robot_id, last_step, totals.fused, totals.peer_fused, totals.gated,
               totals.peer_gated, totals.rejected, rejected_peer_samples, totals.scans_inserted,
               totals.scans_skipped_turning);
  return exit_code;
}

}  // namespace swarm::agent
