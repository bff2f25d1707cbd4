#pragma once

#include <chrono>
#include <string>
#include <string_view>

namespace swarm {

// The systemd notify protocol (sd_notify(3)) through libsystemd: one message per state change
// ("READY=1", "WATCHDOG=1", "STOPPING=1", "STATUS=...") to the socket systemd names in
// NOTIFY_SOCKET. Without NOTIFY_SOCKET (not started by systemd, or not Type=notify) every call
// is a no-op. libsystemd reads NOTIFY_SOCKET on every send, so the environment must not change
// between FromEnvironment() and the last message.
class SdNotifier {
 public:
  using Clock = std::chrono::steady_clock;

  // Disabled: sends nothing.
  SdNotifier() = default;

  // From NOTIFY_SOCKET, WATCHDOG_USEC and WATCHDOG_PID (the watchdog is ours only when
  // WATCHDOG_PID is unset or names this process). A malformed variable disables that part and
  // is reported in `error()`; it is never fatal, the service just runs unsupervised.
  static SdNotifier FromEnvironment();

  bool enabled() const { return enabled_; }
  // Empty when the environment was usable.
  const std::string& error() const { return error_; }
  std::chrono::microseconds watchdog_interval() const { return watchdog_interval_; }

  // Sends `state` (newline-separated assignments) as one message. False when disabled or the
  // send failed (systemd gone): callers go on either way.
  bool Notify(std::string_view state);
  bool Ready() { return Notify("READY=1"); }
  bool Stopping() { return Notify("STOPPING=1"); }

  // Sends WATCHDOG=1 when half the watchdog interval has passed since the last one (systemd's
  // advice: ping at half the interval so one late loop iteration does not kill the service).
  // Call it from the main loop at least that often; `now` is injected for tests.
  bool KeepAlive(Clock::time_point now);

 private:
  bool enabled_ = false;
  std::chrono::microseconds watchdog_interval_{0};
  Clock::time_point last_watchdog_{};
  bool watchdog_sent_ = false;
  std::string error_;
};

}  // namespace swarm
