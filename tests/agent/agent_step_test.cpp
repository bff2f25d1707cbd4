#include "agent/agent_step.h"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <vector>

#include "common/dds/sample_helpers.h"

namespace swarm::agent {
namespace {

// Keeps what one agent publishes, and how much of it each peer has been handed.
class RecordingOutbox : public AgentOutbox {
 public:
  void PublishEstimate(const OwnEstimate& estimate) override { estimates.push_back(estimate); }
  void PublishDetection(const OwnDetection& detection) override {
    detections.push_back(detection);
  }
  void PublishMap(int64_t step, const mapping::OccupancyGrid&) override {
    map_steps.push_back(step);
  }
  void PublishCommsStats(int64_t step, const comms::VirtualChannel&, const StepTotals&) override {
    comms_steps.push_back(step);
  }
  std::vector<OwnEstimate> estimates;
  std::vector<OwnDetection> detections;
  std::vector<int64_t> map_steps;
  std::vector<int64_t> comms_steps;
};

// What a peer's AgentIo hands over: the published types through the wire conversions.
PeerEstimate AsReceived(const OwnEstimate& estimate) {
  return FromEstimateMsg(ToEstimateMsg(estimate)).value();
}

DetectionOfUs AsReceived(const OwnDetection& detection) {
  return FromDetectionMsg(ToDetectionMsg(detection)).value();
}

constexpr double kStepS = 0.032;

// Three robots on the x axis, standing still: 1 at x = 0 (well known), 2 at x = 1, 3 at x = 3.
// Robot 1 sees robot 2 (1 m ahead), robot 2 sees robot 3 (2 m ahead), robot 3 sees nobody.
double StartX(int id) { return id == 1 ? 0.0 : (id == 2 ? 1.0 : 3.0); }
std::vector<swarm_msg_PeerSighting> Sightings(int id) {
  if (id == 1) return {{2, 1.0, 0.0}};
  if (id == 2) return {{3, 2.0, 0.0}};
  return {};
}

AgentStepOptions Options(int id, Mode mode, bool trial) {
  AgentStepOptions options;
  options.robot_id = id;
  options.pipeline.mode = mode;
  options.pipeline.step_s = kStepS;
  options.pipeline.grid.width_cells = 40;
  options.pipeline.grid.height_cells = 40;
  options.pipeline.grid.origin_m = Eigen::Vector2d(-0.4, -0.4);
  options.start_pose = Pose2(StartX(id), 0.0, 0.0);
  const double sigma_m = id == 1 ? 0.01 : 0.5;
  options.start_covariance = Eigen::Vector3d(sigma_m * sigma_m, sigma_m * sigma_m, 1e-4).asDiagonal();
  options.robot_ids = {1, 2, 3};
  options.map_period_s = 2 * kStepS;
  options.lockstep = trial;
  options.stall_timeout_s = 1.0;
  if (trial) options.channel = comms::CommsOptions{};
  return options;
}

OwnedSensorFrame Frame(int id, int64_t step) {
  swarm_msg_SensorFrame sample{};
  sample.robot_id = id;
  sample.step = step;
  sample.stamp_s = kStepS * static_cast<double>(step);
  sample.lidar_angle_increment_rad = 0.01;
  const std::vector<swarm_msg_PeerSighting> sightings = Sightings(id);
  dds::BorrowSequence(sample.sightings, sightings);
  return Own(sample);
}

struct Agent {
  Agent(int robot_id, Mode mode, bool trial)
      : id(robot_id), step(Options(robot_id, mode, trial), &out) {}
  int id;
  RecordingOutbox out;
  AgentStep step;
  size_t estimates_sent = 0;
};

// Hands `to` everything `from` published since the last call: its estimates, and its
// detections of `to` (the adapter drops detections of other robots).
void Deliver(const RecordingOutbox& from, int to_id, AgentStep& to, size_t* estimates_sent,
             size_t* detections_sent) {
  for (; *estimates_sent < from.estimates.size(); ++*estimates_sent) {
    const OwnEstimate& estimate = from.estimates[*estimates_sent];
    to.OnPeerEstimate(AsReceived(estimate), estimate.stamp_s);
  }
  for (; *detections_sent < from.detections.size(); ++*detections_sent) {
    const OwnDetection& detection = from.detections[*detections_sent];
    if (detection.target_id == to_id) to.OnPeerDetection(AsReceived(detection), detection.stamp_s);
  }
}

// A lockstep swarm of three: each call to Exchange delivers every agent's new messages to
// every other agent, as the reliable topics do.
class Swarm {
 public:
  explicit Swarm(Mode mode, bool trial = true) {
    for (const int id : {1, 2, 3}) agents_.push_back(std::make_unique<Agent>(id, mode, trial));
  }
  Agent& operator[](int id) { return *agents_[static_cast<size_t>(id - 1)]; }
  void Exchange(int from, int to) {
    Deliver((*this)[from].out, to, (*this)[to].step, &sent_[{from, to}].first,
            &sent_[{from, to}].second);
  }
  void ExchangeAll() {
    for (const int from : {1, 2, 3}) {
      for (const int to : {1, 2, 3}) {
        if (from != to) Exchange(from, to);
      }
    }
  }
  void EnqueueAll(int64_t step) {
    for (const int id : {1, 2, 3}) (*this)[id].step.Enqueue(Frame(id, step));
  }
  void AdvanceAll(double wall_s) {
    for (const int id : {1, 2, 3}) (*this)[id].step.Advance(wall_s);
  }

 private:
  std::vector<std::unique_ptr<Agent>> agents_;
  std::map<std::pair<int, int>, std::pair<size_t, size_t>> sent_;
};

double PositionVariance(const AgentStep& step) {
  return step.pipeline().covariance()(0, 0) + step.pipeline().covariance()(1, 1);
}

TEST(AgentStepTest, PublishesItsSightingsWithItsEstimateEveryStep) {
  Swarm swarm(Mode::kGreedyNaive);
  swarm.EnqueueAll(0);
  swarm.AdvanceAll(0.0);
  const RecordingOutbox& one = swarm[1].out;
  ASSERT_EQ(one.estimates.size(), 1u);
  EXPECT_EQ(one.estimates[0].step, 0);
  EXPECT_EQ(one.estimates[0].detected_ids, std::vector<int32_t>{2});
  ASSERT_EQ(one.detections.size(), 1u);
  EXPECT_EQ(one.detections[0].detector_id, 1);
  EXPECT_EQ(one.detections[0].target_id, 2);
  EXPECT_DOUBLE_EQ(one.detections[0].range_m, 1.0);
  EXPECT_EQ(one.detections[0].detector_pose, swarm[1].step.pipeline().pose());
  EXPECT_TRUE(swarm[3].out.detections.empty());
  EXPECT_TRUE(swarm[3].out.estimates[0].detected_ids.empty());
}

TEST(AgentStepTest, LockstepWaitsForEveryPeersPreviousStepThenFusesIt) {
  Swarm swarm(Mode::kGreedyNaive);
  swarm.EnqueueAll(0);
  swarm.AdvanceAll(0.0);
  swarm.EnqueueAll(1);
  swarm.AdvanceAll(0.01);  // nobody has its peers' step 0 yet
  for (const int id : {1, 2, 3}) EXPECT_EQ(swarm[id].step.last_step(), 0) << id;

  // Robot 2 needs robot 1's estimate and, since that estimate says robot 1 saw it, robot 1's
  // detection of it; and robot 3's estimate.
  swarm.Exchange(1, 2);
  swarm[2].step.Advance(0.02);
  EXPECT_EQ(swarm[2].step.last_step(), 0);
  EXPECT_FALSE(swarm[2].step.PeersComplete());
  swarm.Exchange(3, 2);
  EXPECT_TRUE(swarm[2].step.PeersComplete());
  swarm[2].step.Advance(0.03);
  EXPECT_EQ(swarm[2].step.last_step(), 1);

  // Step 1 fused both peer measurements of step 0: robot 1's sighting of us and ours of 3.
  const StepTotals& totals = swarm[2].step.pipeline().totals();
  EXPECT_EQ(totals.peer_fused, 2);
  EXPECT_EQ(totals.peer_gated, 0);
  EXPECT_EQ(swarm[2].out.estimates.back().step, 1);
  EXPECT_EQ(swarm[2].out.estimates.back().fused_total, totals.fused);
  // Robot 1 knows where it is; robot 2 started 0.5 m unsure: the fused estimate is far tighter.
  EXPECT_LT(PositionVariance(swarm[2].step), 0.01);
  EXPECT_NEAR(swarm[2].step.pipeline().pose()[kX], 1.0, 0.05);
}

TEST(AgentStepTest, ImuModeNeitherWaitsNorFuses) {
  Swarm swarm(Mode::kImu);
  for (int64_t step = 0; step < 3; ++step) {
    swarm.EnqueueAll(step);
    swarm.AdvanceAll(0.0);
  }
  EXPECT_EQ(swarm[2].step.last_step(), 2);
  EXPECT_EQ(swarm[2].step.pipeline().totals().peer_fused, 0);
  EXPECT_GT(PositionVariance(swarm[2].step), 0.4);
}

TEST(AgentStepTest, ASilentPeerIsDeclaredGoneAfterTheStallTimeout) {
  Swarm swarm(Mode::kGreedyCi);
  swarm.EnqueueAll(0);
  swarm.AdvanceAll(0.0);
  swarm[2].step.Enqueue(Frame(2, 1));
  swarm.Exchange(1, 2);  // robot 3 never reports
  swarm[2].step.Advance(10.0);
  EXPECT_EQ(swarm[2].step.last_step(), 0);
  swarm[2].step.Advance(10.5);
  EXPECT_EQ(swarm[2].step.last_step(), 0);
  swarm[2].step.Advance(11.0);  // 1 s of waiting: robot 3 is gone, robot 1's data is fused
  EXPECT_EQ(swarm[2].step.last_step(), 1);
  EXPECT_EQ(swarm[2].step.pipeline().totals().peer_fused, 1);
  // Gone is not waited for again.
  swarm[2].step.Enqueue(Frame(2, 2));
  swarm.Exchange(1, 2);
  swarm[1].step.Enqueue(Frame(1, 1));
  swarm[1].step.Advance(11.0);  // robot 1 is still waiting for robot 2 and 3's step 0
  EXPECT_EQ(swarm[1].step.last_step(), 0);
}

TEST(AgentStepTest, TheVirtualChannelDecidesWhatMayBeFused) {
  AgentStepOptions options = Options(2, Mode::kGreedyNaive, /*trial=*/true);
  options.channel->faults.loss = 1.0;  // every message lost, but each still arrives
  RecordingOutbox out;
  AgentStep two(options, &out);
  Swarm others(Mode::kGreedyNaive);
  others.EnqueueAll(0);
  others.AdvanceAll(0.0);
  two.Enqueue(Frame(2, 0));
  two.Enqueue(Frame(2, 1));
  two.Advance(0.0);
  EXPECT_EQ(two.last_step(), 0);
  for (const int from : {1, 3}) {
    size_t estimates_sent = 0, detections_sent = 0;
    Deliver(others[from].out, 2, two, &estimates_sent, &detections_sent);
  }
  two.Advance(0.0);
  EXPECT_EQ(two.last_step(), 1);  // the lockstep rule saw every arrival
  EXPECT_EQ(two.pipeline().totals().peer_fused, 0);  // the channel released none of them
  const comms::VirtualChannel* channel = two.channel();
  ASSERT_NE(channel, nullptr);
  const std::map<int, comms::LinkCounters> links = channel->links();
  int64_t dropped = 0;
  for (const auto& [sender, counters] : links) dropped += counters.dropped;
  EXPECT_EQ(dropped, 3);  // two estimates and one detection
}

TEST(AgentStepTest, MapsFollowTheirPeriodWithCommsCountersInATrialOnly) {
  Swarm trial(Mode::kImu, /*trial=*/true);
  Swarm robots(Mode::kImu, /*trial=*/false);
  for (int64_t step = 0; step < 5; ++step) {
    trial[3].step.Enqueue(Frame(3, step));
    trial[3].step.Advance(0.0);
    robots[3].step.Step(Frame(3, step), robots[3].step.ToInput(Frame(3, step).sample));
  }
  // A trial's maps are due from one period (0.064 s) into the run: steps 2 and 4.
  EXPECT_EQ(trial[3].out.map_steps, (std::vector<int64_t>{2, 4}));
  EXPECT_EQ(trial[3].out.comms_steps, (std::vector<int64_t>{2, 4}));
  // A robot's from one period after its first frame (step 0 at 0 s): the same here, no counters.
  EXPECT_EQ(robots[3].out.map_steps, (std::vector<int64_t>{2, 4}));
  EXPECT_TRUE(robots[3].out.comms_steps.empty());
  trial[3].step.PublishFinal();
  EXPECT_EQ(trial[3].out.map_steps.back(), 4);
  EXPECT_EQ(trial[3].out.comms_steps.back(), 4);
}

TEST(AgentStepTest, WithoutAChannelAPeerMessageIsFusedOnArrival) {
  Swarm robots(Mode::kGreedyNaive, /*trial=*/false);
  Agent& two = robots[2];
  two.step.Step(Frame(2, 0), two.step.ToInput(Frame(2, 0).sample));
  robots[1].step.Step(Frame(1, 0), robots[1].step.ToInput(Frame(1, 0).sample));
  robots.Exchange(1, 2);  // robot 3 silent: a robot waits for nobody
  two.step.Step(Frame(2, 1), two.step.ToInput(Frame(2, 1).sample));
  EXPECT_EQ(two.step.pipeline().totals().peer_fused, 1);
}

}  // namespace
}  // namespace swarm::agent
