#include "agent/agent_node.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "agent/agent_io.h"
#include "agent/agent_step.h"
#include "agent/agent_step_options.h"
#include "common/process/exit_codes.h"
#include "common/process/stop_signal.h"

namespace swarm::agent {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Steps every frame the world sends until it reports the trial finished (and we reached its
// last step), it went quiet after finishing, a stop signal or the idle timeout.
int RunTrial(const AgentNodeOptions& options, double stall_timeout_s, AgentIo& io,
             AgentStep& step) {
  const auto started = Clock::now();
  auto last_frame_time = Clock::now();
  while (!StopRequested()) {
    io.Wait(std::chrono::milliseconds(step.has_pending() ? 5 : 100));
    io.TakePeerMessages(step);
    io.TakeFrames([&](const swarm_msg_SensorFrame& frame) {
      if (frame.robot_id == options.robot_id) step.Enqueue(Own(frame));
    });
    const int64_t final_step = io.TakeStatuses(step);
    const int64_t stepped_before = step.last_step();
    step.Advance(SecondsSince(started));
    if (step.last_step() != stepped_before) last_frame_time = Clock::now();

    if (final_step >= 0 && step.last_step() >= final_step) return kExitOk;
    const double idle_s = SecondsSince(last_frame_time);
    if (final_step >= 0 && idle_s > stall_timeout_s + 2.0) return kExitOk;  // the world ended first
    if (idle_s > options.idle_timeout_s) {
      spdlog::error("agent {}: no sensor frame for {:.0f} s (is the world running in run '{}'?)",
                    options.robot_id, idle_s, options.run_id);
      return kExitTimeout;
    }
  }
  return kExitInterrupted;
}

// Lockstep: the peers' messages of the last step are not fused, but they are counted, so wait
// for them as for any step's (bounded alike); otherwise the final counters would depend on
// which of them beat our exit.
void DrainLastStep(double stall_timeout_s, AgentIo& io, AgentStep& step) {
  const auto drain_since = Clock::now();
  while (true) {
    // Goodbyes first: a peer says goodbye only once its messages have reached us, so taking
    // them after its goodbye still counts its last ones (the other order could mark it gone
    // with its last estimate still unread).
    io.TakeStatuses(step);
    io.TakePeerMessages(step);
    if (step.PeersComplete() || SecondsSince(drain_since) >= stall_timeout_s) return;
    io.Wait(std::chrono::milliseconds(5));
  }
}

void LogTotals(int robot_id, const AgentStep& step) {
  const StepTotals& totals = step.pipeline().totals();
  spdlog::info("agent {} done at step {}: fused {} (peer {}), gated {} (peer {}), rejected {} "
               "(+{} peer samples), scans mapped {} / skipped {}",
               robot_id, step.last_step(), totals.fused, totals.peer_fused, totals.gated,
               totals.peer_gated, totals.rejected, step.rejected_peer_samples(),
               totals.scans_inserted, totals.scans_skipped_turning);
}

}  // namespace

int RunAgentNode(const AgentNodeOptions& options) {
  config::Scenario scenario;
  const std::optional<AgentStepOptions> loaded =
      LoadAgentStepOptions(options.scenario_path, options.robot_id, options.mode, &scenario);
  if (!loaded) return kExitBadInput;
  const AgentStepOptions& step_options = *loaded;
  AgentIo io(options.robot_id, options.run_id, options.dds_config);
  AgentStep step(step_options, &io);

  // Volatile topics reach only readers already matched, on both sides: a reader that has not
  // yet matched a writer drops what it sends and does not get it back later. READY waits
  // until every peer, the world and the monitor matched (the monitor's recording reader of
  // detections is not waited for: a missed step-0 detection only changes the drawing), so
  // step 0 is heard by all and a lockstep run is the same every time. Bounded: a peer that
  // never comes is the lockstep stall rule's business.
  if (const std::string missing =
          io.WaitForPeers(scenario.robot_size() - 1, scenario.timing().startup_timeout_s());
      !missing.empty()) {
    spdlog::warn("agent {}: not every peer or the world matched at start ({}); going on",
                 options.robot_id, missing);
  }
  io.PublishStatus(swarm_msg_STATE_READY, -1, 0.0);
  const Pose2& start = step_options.start_pose;
  spdlog::info("agent {} ready: mode {}, run {}, start ({:.3f}, {:.3f}, {:.3f})",
               options.robot_id, ModeName(options.mode), options.run_id, start[kX], start[kY],
               start[kTheta]);

  const double stall_timeout_s = step_options.stall_timeout_s;
  const int exit_code = RunTrial(options, stall_timeout_s, io, step);
  if (step_options.lockstep && IsGreedy(options.mode) && exit_code == kExitOk &&
      step.last_step() >= 0) {
    DrainLastStep(stall_timeout_s, io, step);
  }
  // The final map and estimates must reach the monitor before the goodbye does: the monitor
  // takes the goodbye as "nothing more from this agent".
  step.PublishFinal();
  io.WaitForAcks(std::chrono::seconds(5));
  io.PublishStatus(exit_code == kExitOk ? swarm_msg_STATE_FINISHED : swarm_msg_STATE_FAILED,
                   step.last_step(), step.last_stamp_s());
  io.WaitForStatusAcks(std::chrono::seconds(2));
  LogTotals(options.robot_id, step);
  return exit_code;
}

}  // namespace swarm::agent
