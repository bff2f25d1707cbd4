#include "common/process/sd_notify.h"

#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

namespace swarm {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;

// What systemd does: a bound unix datagram socket that collects the service's messages.
class FakeSystemd {
 public:
  // `name` starting with '@' binds an abstract socket.
  explicit FakeSystemd(std::string name) : name_(std::move(name)) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::memcpy(address.sun_path, name_.data(), name_.size());
    if (name_[0] == '@') address.sun_path[0] = '\0';
    const auto length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name_.size());
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<const sockaddr*>(&address), length) == 0;
  }
  ~FakeSystemd() {
    if (fd_ >= 0) ::close(fd_);
    if (name_[0] == '/') ::unlink(name_.c_str());
  }
  bool bound() const { return bound_; }
  const std::string& name() const { return name_; }

  // The next datagram, or nullopt after `timeout` (bounded: a missing message fails, not hangs).
  std::optional<std::string> Receive(milliseconds timeout = milliseconds(1000)) {
    pollfd waiting{fd_, POLLIN, 0};
    if (::poll(&waiting, 1, static_cast<int>(timeout.count())) != 1) return std::nullopt;
    std::array<char, 512> buffer{};
    const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
    if (n < 0) return std::nullopt;
    return std::string(buffer.data(), static_cast<std::size_t>(n));
  }

 private:
  std::string name_;
  int fd_ = -1;
  bool bound_ = false;
};

// The environment systemd gives a Type=notify service; cleared again when it goes.
class ServiceEnvironment {
 public:
  ServiceEnvironment(const std::string& socket, std::optional<std::string> watchdog_usec,
                     std::optional<std::string> watchdog_pid = std::nullopt) {
    ::setenv("NOTIFY_SOCKET", socket.c_str(), 1);
    Set("WATCHDOG_USEC", watchdog_usec);
    Set("WATCHDOG_PID", watchdog_pid);
  }
  ~ServiceEnvironment() {
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
    ::unsetenv("WATCHDOG_PID");
  }
  ServiceEnvironment(const ServiceEnvironment&) = delete;
  ServiceEnvironment& operator=(const ServiceEnvironment&) = delete;

 private:
  static void Set(const char* name, const std::optional<std::string>& value) {
    if (value) {
      ::setenv(name, value->c_str(), 1);
    } else {
      ::unsetenv(name);
    }
  }
};

std::string TempSocketPath() {
  return "/tmp/sd_notify_test_" + std::to_string(::getpid()) + "_" +
         std::to_string(std::rand()) + ".sock";
}

TEST(SdNotifierTest, PathSocketReceivesReadyWatchdogAndStopping) {
  FakeSystemd systemd(TempSocketPath());
  ASSERT_TRUE(systemd.bound());
  ServiceEnvironment environment(systemd.name(), std::nullopt);
  SdNotifier notifier = SdNotifier::FromEnvironment();
  ASSERT_TRUE(notifier.enabled()) << notifier.error();
  EXPECT_TRUE(notifier.error().empty()) << notifier.error();
  EXPECT_TRUE(notifier.Ready());
  EXPECT_EQ(systemd.Receive(), "READY=1");
  EXPECT_TRUE(notifier.Notify("STATUS=stalled 1.2 s"));
  EXPECT_EQ(systemd.Receive(), "STATUS=stalled 1.2 s");
  EXPECT_TRUE(notifier.Stopping());
  EXPECT_EQ(systemd.Receive(), "STOPPING=1");
}

TEST(SdNotifierTest, AbstractSocketNameStartingWithAt) {
  FakeSystemd systemd("@sd_notify_test/" + std::to_string(::getpid()));
  ASSERT_TRUE(systemd.bound());
  ServiceEnvironment environment(systemd.name(), std::nullopt);
  SdNotifier notifier = SdNotifier::FromEnvironment();
  EXPECT_TRUE(notifier.Ready());
  EXPECT_EQ(systemd.Receive(), "READY=1");
}

TEST(SdNotifierTest, WatchdogPingsAtHalfTheInterval) {
  FakeSystemd systemd(TempSocketPath());
  ASSERT_TRUE(systemd.bound());
  ServiceEnvironment environment(systemd.name(), "2000000");  // WatchdogSec=2
  SdNotifier notifier = SdNotifier::FromEnvironment();
  ASSERT_EQ(notifier.watchdog_interval(), microseconds(2'000'000));
  const auto t0 = SdNotifier::Clock::time_point{} + std::chrono::hours(1);
  EXPECT_TRUE(notifier.KeepAlive(t0));  // the first call pings at once
  EXPECT_EQ(systemd.Receive(), "WATCHDOG=1");
  EXPECT_FALSE(notifier.KeepAlive(t0 + milliseconds(999)));
  EXPECT_TRUE(notifier.KeepAlive(t0 + milliseconds(1000)));
  EXPECT_EQ(systemd.Receive(), "WATCHDOG=1");
  EXPECT_FALSE(notifier.KeepAlive(t0 + milliseconds(1500)));
  EXPECT_TRUE(notifier.KeepAlive(t0 + milliseconds(2100)));
  EXPECT_EQ(systemd.Receive(), "WATCHDOG=1");
  EXPECT_EQ(systemd.Receive(milliseconds(50)), std::nullopt);  // nothing else was sent
}

TEST(SdNotifierTest, NoWatchdogIntervalMeansNoPings) {
  FakeSystemd systemd(TempSocketPath());
  ASSERT_TRUE(systemd.bound());
  ServiceEnvironment environment(systemd.name(), std::nullopt);
  SdNotifier notifier = SdNotifier::FromEnvironment();
  EXPECT_TRUE(notifier.enabled());
  EXPECT_FALSE(notifier.KeepAlive(SdNotifier::Clock::now()));
  EXPECT_EQ(systemd.Receive(milliseconds(50)), std::nullopt);
}

TEST(SdNotifierTest, UnsetNotifySocketIsANoOp) {
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
  SdNotifier notifier = SdNotifier::FromEnvironment();
  EXPECT_FALSE(notifier.enabled());
  EXPECT_TRUE(notifier.error().empty());
  EXPECT_FALSE(notifier.Ready());
  EXPECT_FALSE(notifier.KeepAlive(SdNotifier::Clock::now()));
  EXPECT_FALSE(notifier.Stopping());
}

TEST(SdNotifierTest, FromEnvironmentReadsSocketAndWatchdogForThisProcess) {
  FakeSystemd systemd(TempSocketPath());
  ASSERT_TRUE(systemd.bound());
  ::setenv("NOTIFY_SOCKET", systemd.name().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "5000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  SdNotifier notifier = SdNotifier::FromEnvironment();
  EXPECT_TRUE(notifier.enabled());
  EXPECT_EQ(notifier.watchdog_interval(), microseconds(5'000'000));
  EXPECT_TRUE(notifier.KeepAlive(SdNotifier::Clock::now()));
  EXPECT_EQ(systemd.Receive(), "WATCHDOG=1");

  // Another process's watchdog (a parent's variables inherited): notify, but never ping.
  ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);
  SdNotifier child = SdNotifier::FromEnvironment();
  EXPECT_TRUE(child.enabled());
  EXPECT_EQ(child.watchdog_interval(), microseconds(0));
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
}

TEST(SdNotifierTest, MalformedEnvironmentIsReportedNotFatal) {
  ::setenv("NOTIFY_SOCKET", "relative/path", 1);
  ::unsetenv("WATCHDOG_USEC");
  SdNotifier relative = SdNotifier::FromEnvironment();
  EXPECT_FALSE(relative.enabled());
  EXPECT_NE(relative.error().find("NOTIFY_SOCKET"), std::string::npos);

  ::setenv("NOTIFY_SOCKET", ("/" + std::string(200, 'x')).c_str(), 1);
  EXPECT_FALSE(SdNotifier::FromEnvironment().enabled());

  FakeSystemd systemd(TempSocketPath());
  ASSERT_TRUE(systemd.bound());
  ::setenv("NOTIFY_SOCKET", systemd.name().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "soon", 1);
  SdNotifier bad_watchdog = SdNotifier::FromEnvironment();
  EXPECT_TRUE(bad_watchdog.enabled());  // still notifies READY/STOPPING
  EXPECT_EQ(bad_watchdog.watchdog_interval(), microseconds(0));
  EXPECT_NE(bad_watchdog.error().find("WATCHDOG_USEC"), std::string::npos);
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
}

TEST(SdNotifierTest, SendToAVanishedSocketFailsQuietly) {
  std::string path;
  {
    FakeSystemd systemd(TempSocketPath());
    ASSERT_TRUE(systemd.bound());
    path = systemd.name();
  }
  ServiceEnvironment environment(path, std::nullopt);
  SdNotifier notifier = SdNotifier::FromEnvironment();
  EXPECT_TRUE(notifier.enabled());
  EXPECT_FALSE(notifier.Ready());
}

}  // namespace
}  // namespace swarm
