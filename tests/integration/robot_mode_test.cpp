// The agent in robot mode (`agent --robot`) against a real-time sensor stream that this test
// publishes itself, like a robot's drivers would: 32 ms frames, a duplicate, an out-of-order
// frame, a NaN frame and a NaN LiDAR beam, then 1.6 s of silence, then frames again. Asserts
// that the agent reported the stall and the resume, kept publishing during the gap (dead
// reckoning or holding, by flag), stayed finite, counted every refused frame and stopped
// cleanly on SIGTERM. Everything is bounded: the agent is killed if it outlives the test.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/participant.h"
#include "common/dds/topics.h"
#include "tests/integration/run_command.h"

extern char** environ;

namespace swarm {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

constexpr int kRobotId = 3;  // the paper scenario's robot 3 starts at (3.5, -3.5), facing +y
constexpr double kStepS = 0.032;
constexpr double kWheelRateRadS = 4.0;  // both wheels: 0.39 m/s straight ahead
constexpr double kWheelRadiusM = 0.0975;
constexpr double kHeadingRad = 1.571;
constexpr int kFramesBeforeGap = 45;
constexpr double kGapS = 1.6;
constexpr int kFramesAfterGap = 25;
constexpr double kStallAfterS = 0.4;  // generous: this VM's two cores are shared

struct ReceivedEstimate {
  double wall_s;  // since the stream started
  swarm_msg_PoseEstimate msg;
};

struct RobotRun {
  int exit_code = -1;
  std::string log;
  std::vector<ReceivedEstimate> estimates;
  double gap_start_s = 0.0;  // wall time of the last frame before the gap
  double gap_end_s = 0.0;    // and of the first after
  double pre_gap_y_m = 0.0;  // the agent's estimate right after the last frame before the gap
  double pre_gap_trace = 0.0;
  std::vector<std::string> notifications;  // what the agent told "systemd", in order
};

// Stands in for systemd: an abstract unix datagram socket named in the child's NOTIFY_SOCKET.
class NotifyCollector {
 public:
  explicit NotifyCollector(const std::string& name) : name_("@" + name) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::memcpy(address.sun_path + 1, name.data(), name.size());
    const auto length =
        static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size());
    if (fd_ >= 0 && ::bind(fd_, reinterpret_cast<const sockaddr*>(&address), length) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~NotifyCollector() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool bound() const { return fd_ >= 0; }
  const std::string& name() const { return name_; }
  void Drain(std::vector<std::string>* into) {
    pollfd waiting{fd_, POLLIN, 0};
    while (fd_ >= 0 && ::poll(&waiting, 1, 0) == 1) {
      char buffer[256];
      const ssize_t n = ::recv(fd_, buffer, sizeof(buffer), 0);
      if (n <= 0) return;
      into->emplace_back(buffer, static_cast<std::size_t>(n));
    }
  }

 private:
  std::string name_;
  int fd_ = -1;
};

// The agent as a child process, its output in a file; killed on destruction if still running.
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::string& log_path) {
    std::vector<char*> argv;
    for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  bool started() const { return pid_ > 0; }
  bool running() {
    int status = 0;
    if (pid_ <= 0) return false;
    const pid_t done = ::waitpid(pid_, &status, WNOHANG);
    if (done == 0) return true;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    pid_ = -1;
    return false;
  }
  // SIGTERM, then up to `timeout` for the exit; -1 when it had to be killed.
  int Stop(Seconds timeout) {
    if (!running()) return exit_code_;
    ::kill(pid_, SIGTERM);
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      if (!running()) return exit_code_;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

swarm_msg_SensorFrame MakeFrame(int64_t step, std::vector<float>& ranges) {
  const double t = kStepS * static_cast<double>(step);
  swarm_msg_SensorFrame frame{};
  frame.robot_id = kRobotId;
  frame.step = step;
  frame.stamp_s = t;
  frame.encoder_left_rad = kWheelRateRadS * t;
  frame.encoder_right_rad = kWheelRateRadS * t;
  frame.imu_yaw_rad = kHeadingRad;
  frame.lidar_angle_min_rad = -1.5;
  frame.lidar_angle_increment_rad = 0.1;
  frame.lidar_ranges_m._buffer = ranges.data();
  frame.lidar_ranges_m._length = static_cast<uint32_t>(ranges.size());
  frame.lidar_ranges_m._maximum = frame.lidar_ranges_m._length;
  frame.lidar_ranges_m._release = false;
  return frame;
}

double TrueY(int64_t step) {
  return -3.5 + kWheelRadiusM * kWheelRateRadS * kStepS * static_cast<double>(step);
}

double Trace(const swarm_msg_PoseEstimate& msg) {
  return msg.covariance[0] + msg.covariance[4] + msg.covariance[8];
}

bool Finite(const swarm_msg_PoseEstimate& msg) {
  bool finite = std::isfinite(msg.x_m) && std::isfinite(msg.y_m) && std::isfinite(msg.theta_rad) &&
                std::isfinite(msg.stamp_s);
  for (const double c : msg.covariance) finite = finite && std::isfinite(c);
  return finite;
}

int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

RobotRun RunRobotAgent(const std::string& policy) {
  RobotRun run;
  const std::string dir = testing::MakeTempDir("robot-mode-" + policy);
  const std::string log_path = dir + "/agent.log";
  const std::string run_id = "robot-test-" + std::to_string(::getpid()) + "-" + policy;
  dds::Participant participant(dds::kDomainId, "", run_id);
  dds::Topic<swarm_msg_SensorFrame> frame_topic(participant, kRobotId);
  dds::Topic<swarm_msg_PoseEstimate> estimate_topic(participant);
  dds::Writer<swarm_msg_SensorFrame> frames(participant, frame_topic);
  dds::Reader<swarm_msg_PoseEstimate> estimates(participant, estimate_topic);

  // The child inherits this environment: a 1 s watchdog, so it pings every 0.5 s.
  NotifyCollector systemd(run_id);
  if (!systemd.bound()) return run;
  ::setenv("NOTIFY_SOCKET", systemd.name().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "1000000", 1);
  ::unsetenv("WATCHDOG_PID");
  Child agent({SWARM_BIN_DIR "/agent", "--robot", "--id", std::to_string(kRobotId), "--mode",
               "greedy", "--scenario", SWARM_SCENARIO_DIR "/paper.pbtxt", "--run-id", run_id,
               "--stall-after", std::to_string(kStallAfterS), "--stall-policy", policy},
              log_path);
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  if (!agent.started()) return run;
  const auto matched_by = Clock::now() + std::chrono::seconds(30);
  while ((frames.MatchedReaders() < 1 || estimates.MatchedWriters() < 1) &&
         Clock::now() < matched_by && agent.running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (frames.MatchedReaders() < 1) return run;

  const auto stream_start = Clock::now();
  const auto wall_s = [&] { return Seconds(Clock::now() - stream_start).count(); };
  const auto collect = [&] {
    systemd.Drain(&run.notifications);
    estimates.TakeEach([&](const swarm_msg_PoseEstimate& msg) {
      if (msg.robot_id == kRobotId) run.estimates.push_back({wall_s(), msg});
    });
  };
  // Paces to the wall clock from the stream's start, collecting estimates meanwhile.
  const auto wait_until = [&](double at_s) {
    while (wall_s() < at_s) {
      collect();
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
  };
  std::vector<float> ranges(31, std::numeric_limits<float>::infinity());
  ranges[15] = 2.0f;
  const auto send = [&](int64_t step) { frames.Write(MakeFrame(step, ranges)); };

  for (int64_t k = 0; k < kFramesBeforeGap; ++k) {
    wait_until(kStepS * static_cast<double>(k));
    send(k);
    if (k == 20) send(20);  // a duplicate
    if (k == 25) send(22);  // out of order
    if (k == 30) {
      std::vector<float> scratch = ranges;
      swarm_msg_SensorFrame bad = MakeFrame(31, scratch);
      bad.encoder_left_rad = std::numeric_limits<double>::quiet_NaN();
      frames.Write(bad);  // refused; the real step 31 follows
    }
    if (k == 35) {
      std::vector<float> faulty = ranges;
      faulty[3] = std::numeric_limits<float>::quiet_NaN();
      frames.Write(MakeFrame(36, faulty));  // accepted, scan not mapped; 36 is not sent again
      ++k;
    }
  }
  run.gap_start_s = wall_s();
  wait_until(run.gap_start_s + 0.15);
  if (!run.estimates.empty()) {
    run.pre_gap_y_m = run.estimates.back().msg.y_m;
    run.pre_gap_trace = Trace(run.estimates.back().msg);
  }
  // The robot keeps driving through the gap: the first frame after it carries the encoders'
  // whole travel.
  const int64_t resume_step =
      kFramesBeforeGap + static_cast<int64_t>(std::lround(kGapS / kStepS));
  wait_until(run.gap_start_s + kGapS);
  run.gap_end_s = wall_s();
  for (int64_t k = resume_step; k < resume_step + kFramesAfterGap; ++k) {
    wait_until(run.gap_end_s + kStepS * static_cast<double>(k - resume_step));
    send(k);
  }
  wait_until(wall_s() + 0.3);
  run.exit_code = agent.Stop(std::chrono::seconds(10));
  collect();
  std::ifstream log(log_path);
  std::stringstream text;
  text << log.rdbuf();
  run.log = text.str();
  return run;
}

// What both policies must do.
void ExpectCommonBehaviour(const RobotRun& run) {
  SCOPED_TRACE(run.log);
  EXPECT_EQ(run.exit_code, 0);
  ASSERT_GT(run.estimates.size(), 40u);
  for (const ReceivedEstimate& e : run.estimates) ASSERT_TRUE(Finite(e.msg)) << e.wall_s;

  // One stall line and one resume line per stall; the gap's stall is at least as long as the
  // silence the stream made (minus scheduling slack).
  const int stalls = Count(run.log, "sensor stream stalled");
  EXPECT_GE(stalls, 1);
  EXPECT_EQ(Count(run.log, "sensor stream resumed"), stalls);
  std::smatch match;
  double longest_gap_s = 0.0;
  const std::regex resumed("resumed after a ([0-9.]+) s gap");
  for (auto it = std::sregex_iterator(run.log.begin(), run.log.end(), resumed);
       it != std::sregex_iterator(); ++it) {
    longest_gap_s = std::max(longest_gap_s, std::stod((*it)[1].str()));
  }
  EXPECT_GT(longest_gap_s, kGapS - 0.2);

  // The notify protocol: ready first, watchdog pings while running (the run lasts about 4 s,
  // at 0.5 s per ping), the stall as STATUS, stopping last.
  ASSERT_FALSE(run.notifications.empty());
  EXPECT_EQ(run.notifications.front(), "READY=1");
  EXPECT_EQ(run.notifications.back(), "STOPPING=1");
  EXPECT_GE(std::count(run.notifications.begin(), run.notifications.end(), "WATCHDOG=1"), 4);
  EXPECT_GE(std::count(run.notifications.begin(), run.notifications.end(),
                       "STATUS=sensor stream stalled"), 1);

  // Counted refusals (done line). A duplicate and a stale frame are sent; when the agent is
  // slow to wake, both can arrive in one batch with the steps they repeat, and it counts the
  // stale one as a duplicate (it sorts a batch by step first): two either way.
  const std::regex refused(
      "refused 3 \\(duplicate ([0-9]+), out of order ([0-9]+), non-finite 1, stamp not "
      "increasing 0, wrong robot 0\\)");
  ASSERT_TRUE(std::regex_search(run.log, match, refused));
  EXPECT_EQ(std::stoi(match[1].str()) + std::stoi(match[2].str()), 2);
  EXPECT_NE(run.log.find("unmapped NaN scans 1"), std::string::npos);

  // A steady stream of estimates during the stall: no silence near the publish period's
  // multiple, and at least half the ticks.
  std::vector<double> in_gap;
  for (const ReceivedEstimate& e : run.estimates) {
    if (e.wall_s > run.gap_start_s + kStallAfterS + 0.1 && e.wall_s < run.gap_end_s) {
      in_gap.push_back(e.wall_s);
    }
  }
  const double window_s = run.gap_end_s - (run.gap_start_s + kStallAfterS + 0.1);
  EXPECT_GE(static_cast<double>(in_gap.size()), 0.5 * window_s / kStepS);
  for (std::size_t i = 1; i < in_gap.size(); ++i) EXPECT_LT(in_gap[i] - in_gap[i - 1], 0.25);

  // After the resume the filter took the encoders' travel over the gap: close to the truth.
  const swarm_msg_PoseEstimate& last = run.estimates.back().msg;
  EXPECT_NEAR(last.y_m, TrueY(last.step), 0.1);
  EXPECT_NEAR(last.x_m, 3.5, 0.1);
}

std::vector<swarm_msg_PoseEstimate> DuringStall(const RobotRun& run) {
  std::vector<swarm_msg_PoseEstimate> during;
  for (const ReceivedEstimate& e : run.estimates) {
    if (e.wall_s > run.gap_start_s + kStallAfterS + 0.1 && e.wall_s < run.gap_end_s - 0.05) {
      during.push_back(e.msg);
    }
  }
  return during;
}

TEST(RobotModeTest, PredictPolicyDeadReckonsThroughAStallWithGrowingCovariance) {
  const RobotRun run = RunRobotAgent("predict");
  ExpectCommonBehaviour(run);
  SCOPED_TRACE(run.log);
  const auto during = DuringStall(run);
  ASSERT_GT(during.size(), 5u);
  for (std::size_t i = 1; i < during.size(); ++i) {
    EXPECT_GE(during[i].y_m, during[i - 1].y_m);            // still driving forward
    EXPECT_GT(Trace(during[i]), Trace(during[i - 1]));     // less and less sure
    EXPECT_GT(during[i].stamp_s, during[i - 1].stamp_s);   // valid at the publish time
  }
  // About 0.39 m/s over the second of stall the window covers.
  EXPECT_GT(during.back().y_m - run.pre_gap_y_m, 0.2);
  EXPECT_GT(Trace(during.back()), run.pre_gap_trace);
}

TEST(RobotModeTest, HoldPolicyKeepsTheLastEstimateThroughAStall) {
  const RobotRun run = RunRobotAgent("hold");
  ExpectCommonBehaviour(run);
  SCOPED_TRACE(run.log);
  const auto during = DuringStall(run);
  ASSERT_GT(during.size(), 5u);
  for (const swarm_msg_PoseEstimate& msg : during) {
    EXPECT_EQ(msg.y_m, during.front().y_m);
    EXPECT_EQ(Trace(msg), Trace(during.front()));
  }
  EXPECT_NEAR(during.front().y_m, run.pre_gap_y_m, 1e-12);
}

}  // namespace
}  // namespace swarm
