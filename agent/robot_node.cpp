#include "agent/robot_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "agent/agent_io.h"
#include "agent/agent_step.h"
#include "agent/agent_step_options.h"
#include "agent/frame_screen.h"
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

// What robot mode adds around the step logic: the frame screen, the stall monitor and the
// wall clock's tick grid, at which a stalled robot still publishes.
class RobotLoop {
 public:
  RobotLoop(const RobotNodeOptions& options, const AgentStepOptions& step_options, AgentIo& io,
            AgentStep& step, SdNotifier& notifier)
      : options_(options), io_(io), step_(step), notifier_(notifier),
        period_s_(step_options.pipeline.step_s), stall_(options.stall, Now()),
        screen_(options.robot_id) {
    reckoning_.step_s = step_options.pipeline.step_s;
    reckoning_.geometry = step_options.pipeline.geometry;
    reckoning_.motion_noise = step_options.pipeline.motion_noise;
    reckoning_.rate_sigma_rad_s = options.rate_sigma_rad_s;
  }

  // Until a stop signal.
  void Run();
  void LogDone() const;

 private:
  double Now() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  void OnFrame(const OwnedSensorFrame& frame, double now);
  void OnStall(double gap_s);
  // While stalled: the estimate at the wall clock's now, at the steady tick rate.
  void PublishStalled(double now);

  const RobotNodeOptions& options_;
  AgentIo& io_;
  AgentStep& step_;
  SdNotifier& notifier_;
  const Clock::time_point start_ = Clock::now();
  const double period_s_;
  DeadReckoningOptions reckoning_;
  StallMonitor stall_;
  FrameScreen screen_;
  WheelRates rates_;
  double last_frame_wall_s_ = Now();
  int64_t stall_estimates_ = 0;
};

void RobotLoop::Run() {
  double next_tick_s = Now() + period_s_;
  std::vector<OwnedSensorFrame> batch;
  while (!StopRequested()) {
    const double wait_s = std::clamp(next_tick_s - Now(), 0.0, period_s_);
    io_.Wait(std::chrono::microseconds(static_cast<int64_t>(wait_s * 1e6)));
    const double now = Now();
    io_.TakePeerMessages(step_);
    io_.TakeStatuses(step_);
    // The stall is judged before this wake-up's frames, so a frame that ends a long silence
    // reports the stall and then the resume, in that order.
    if (const auto event = stall_.OnTick(now)) OnStall(event->gap_s);

    batch.clear();
    io_.TakeFrames([&](const swarm_msg_SensorFrame& frame) { batch.push_back(Own(frame)); });
    // Reordering within one wake-up is harmless; across wake-ups an older frame is refused.
    std::stable_sort(batch.begin(), batch.end(), [](const auto& a, const auto& b) {
      return a.sample.step < b.sample.step;
    });
    for (const OwnedSensorFrame& frame : batch) OnFrame(frame, now);

    if (now >= next_tick_s) {
      if (stall_.stalled()) PublishStalled(now);
      notifier_.KeepAlive(Clock::now());
      next_tick_s += period_s_;
      // After a long pause (a suspended process) restart the grid instead of bursting.
      if (next_tick_s <= now) next_tick_s = now + period_s_;
    }
  }
}

void RobotLoop::OnFrame(const OwnedSensorFrame& frame, double now) {
  const int id = options_.robot_id;
  const FrameScreen::Verdict verdict = screen_.Check(frame.sample);
  if (!verdict.accepted()) {
    // One line per reason: a faulty driver repeats its fault at 30 Hz.
    if (screen_.rejected(verdict.rejection) == 1) {
      spdlog::warn("agent {}: refused a sensor frame: {} (step {}, last {}); further ones are "
                   "only counted", id, FrameRejectionName(verdict.rejection), frame.sample.step,
                   step_.last_step());
    }
    return;
  }
  const int64_t last_step = step_.last_step();
  if (const auto event = stall_.OnFrame(now)) {
    spdlog::info("agent {}: sensor stream resumed after a {:.2f} s gap (step {} -> {}, {} "
                 "frames missing); the filter takes the encoders' travel over the gap",
                 id, event->gap_s, last_step, frame.sample.step,
                 last_step >= 0 ? frame.sample.step - last_step - 1 : 0);
    notifier_.Notify("STATUS=running");
  }
  if (!verdict.scan_usable && screen_.unusable_scans() == 1) {
    spdlog::warn("agent {}: LiDAR scan with NaN ranges at step {}: not mapped (further ones "
                 "are only counted)", id, frame.sample.step);
  }
  StepInput input = step_.ToInput(frame.sample);
  if (!verdict.scan_usable) input.scan.ranges_m.clear();
  const double dt_s = frame.sample.stamp_s - step_.last_stamp_s();
  if (last_step >= 0 && dt_s > 0.0) {
    rates_ = {input.odometry.left_rad / dt_s, input.odometry.right_rad / dt_s};
  }
  step_.Step(frame, std::move(input));
  last_frame_wall_s_ = now;
}

void RobotLoop::OnStall(double gap_s) {
  spdlog::warn("agent {}: sensor stream stalled: no frame for {:.2f} s after step {}; {}, "
               "publishing every {:.0f} ms", options_.robot_id, gap_s, step_.last_step(),
               options_.stall.policy == StallPolicy::kPredict
                   ? fmt::format("dead reckoning from the last wheel rates ({:.2f}, {:.2f} "
                                 "rad/s) for up to {:.1f} s, then holding",
                                 rates_.left_rad_s, rates_.right_rad_s,
                                 options_.stall.max_predict_s)
                   : std::string("holding the last estimate"),
               period_s_ * 1e3);
  notifier_.Notify("STATUS=sensor stream stalled");
}

void RobotLoop::PublishStalled(double now) {
  const AgentPipeline& pipeline = step_.pipeline();
  const double span_s = stall_.PredictSpan(now);
  const ReckonedPose reckoned =
      span_s > 0.0 ? DeadReckon(pipeline.pose(), pipeline.covariance(), rates_, span_s, reckoning_)
                   : ReckonedPose{pipeline.pose(), pipeline.covariance()};
  // Nothing is sensed during a stall: no detections.
  OwnEstimate estimate = step_.CurrentEstimate(
      step_.last_step(), step_.last_stamp_s() + (now - last_frame_wall_s_), {});
  estimate.pose = reckoned.pose;
  estimate.covariance = reckoned.covariance;
  io_.PublishEstimate(estimate);
  ++stall_estimates_;
}

void RobotLoop::LogDone() const {
  const double now = Now();
  const AgentPipeline& pipeline = step_.pipeline();
  const StepTotals& totals = pipeline.totals();
  spdlog::info(
      "agent {} done (robot mode) at step {}: frames accepted {}, refused {} (duplicate {}, out "
      "of order {}, non-finite {}, stamp not increasing {}, wrong robot {}), unmapped NaN scans "
      "{}; stalls {} (longest gap {:.2f} s, {} estimates published while stalled, now {}); "
      "fused {} (peer {}), gated {} (peer {}), rejected {} (+{} peer samples); final pose "
      "({:.3f}, {:.3f}, {:.3f}), covariance trace {:.3g}",
      options_.robot_id, step_.last_step(), screen_.accepted(), screen_.rejected_total(),
      screen_.rejected(FrameRejection::kDuplicate), screen_.rejected(FrameRejection::kOutOfOrder),
      screen_.rejected(FrameRejection::kNonFinite),
      screen_.rejected(FrameRejection::kStampNotIncreasing),
      screen_.rejected(FrameRejection::kWrongRobot), screen_.unusable_scans(), stall_.stalls(),
      std::max(stall_.longest_gap_s(), stall_.SinceLastFrame(now)), stall_estimates_,
      BasisName(stall_.Basis(now)), totals.fused, totals.peer_fused, totals.gated,
      totals.peer_gated, totals.rejected, step_.rejected_peer_samples(), pipeline.pose()[kX],
      pipeline.pose()[kY], pipeline.pose()[kTheta], pipeline.covariance().trace());
}

void LogReady(const RobotNodeOptions& options, const Pose2& start, const SdNotifier& notifier) {
  spdlog::info("agent {} ready (robot mode): mode {}, run {}, start ({:.3f}, {:.3f}, {:.3f}), "
               "stall after {:.2f} s: {}, systemd notify {}{}",
               options.robot_id, ModeName(options.mode), options.run_id, start[kX], start[kY],
               start[kTheta], options.stall.stall_after_s,
               options.stall.policy == StallPolicy::kPredict
                   ? fmt::format("predict (dead reckoning up to {:.1f} s)", options.stall.max_predict_s)
                   : std::string("hold"),
               notifier.enabled() ? "on" : "off",
               notifier.watchdog_interval().count() > 0
                   ? fmt::format(", watchdog {:.1f} s",
                                 1e-6 * static_cast<double>(notifier.watchdog_interval().count()))
                   : std::string());
}

}  // namespace

int RunRobotNode(const RobotNodeOptions& options) {
  config::Scenario scenario;
  std::optional<AgentStepOptions> loaded =
      LoadAgentStepOptions(options.scenario_path, options.robot_id, options.mode, &scenario);
  if (!loaded) return kExitBadInput;
  AgentStepOptions& step_options = *loaded;
  // A robot has no virtual channel and waits for nobody (no lockstep).
  step_options.channel.reset();
  step_options.lockstep = false;

  SdNotifier notifier = SdNotifier::FromEnvironment();
  if (!notifier.error().empty()) {
    spdlog::warn("agent {}: systemd notify: {}", options.robot_id, notifier.error());
  }
  AgentIo io(options.robot_id, options.run_id, options.dds_config);
  AgentStep step(step_options, &io);
  RobotLoop loop(options, step_options, io, step, notifier);

  io.PublishStatus(swarm_msg_STATE_READY, -1, 0.0);
  notifier.Ready();
  LogReady(options, step_options.start_pose, notifier);
  loop.Run();

  notifier.Stopping();
  spdlog::info("agent {}: stop signal {} received; publishing the final map", options.robot_id,
               StopSignalNumber());
  step.PublishFinal();
  io.PublishStatus(swarm_msg_STATE_FINISHED, step.last_step(), step.last_stamp_s());
  io.WaitForAcks(std::chrono::seconds(2));
  io.WaitForStatusAcks(std::chrono::seconds(2));
  loop.LogDone();
  return kExitOk;
}

}  // namespace swarm::agent
