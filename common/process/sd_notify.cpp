#include "common/process/sd_notify.h"

#include <sys/un.h>
#include <systemd/sd-daemon.h>

#include <cstdlib>
#include <cstring>

namespace swarm {
namespace {

// libsystemd finds a bad NOTIFY_SOCKET only when a message fails to go; checking its form here
// puts the reason in the service's log at start instead. Empty when sd_notify can use it.
std::string NotifySocketProblem(const std::string& address) {
  if (address.rfind("vsock:", 0) == 0) return "";  // a VM's host; libsystemd parses it
  if (address[0] != '/' && address[0] != '@') {
    return "NOTIFY_SOCKET '" + address + "' is neither a path nor an abstract '@' name";
  }
  if (address.size() > sizeof(sockaddr_un{}.sun_path)) {
    return "NOTIFY_SOCKET is longer than a unix socket address (" +
           std::to_string(sizeof(sockaddr_un{}.sun_path)) + " bytes)";
  }
  return "";
}

}  // namespace

SdNotifier SdNotifier::FromEnvironment() {
  SdNotifier notifier;
  const char* socket_address = std::getenv("NOTIFY_SOCKET");
  if (socket_address == nullptr || socket_address[0] == '\0') return notifier;
  notifier.error_ = NotifySocketProblem(socket_address);
  if (!notifier.error_.empty()) return notifier;
  notifier.enabled_ = true;

  uint64_t usec = 0;
  const int watchdog = sd_watchdog_enabled(0, &usec);
  if (watchdog > 0) {
    notifier.watchdog_interval_ = std::chrono::microseconds(static_cast<int64_t>(usec));
  } else if (watchdog < 0) {
    const char* usec_text = std::getenv("WATCHDOG_USEC");
    const char* pid_text = std::getenv("WATCHDOG_PID");
    notifier.error_ = std::string("WATCHDOG_USEC '") + (usec_text ? usec_text : "") +
                      "' / WATCHDOG_PID '" + (pid_text ? pid_text : "") + "' unusable (" +
                      std::strerror(-watchdog) + "): running without the watchdog";
  }
  return notifier;
}

bool SdNotifier::Notify(std::string_view state) {
  if (!enabled_) return false;
  const std::string message(state);  // sd_notify wants a C string
  return sd_notify(0, message.c_str()) > 0;
}

bool SdNotifier::KeepAlive(Clock::time_point now) {
  if (!enabled_ || watchdog_interval_.count() == 0) return false;
  if (watchdog_sent_ && now - last_watchdog_ < watchdog_interval_ / 2) return false;
  if (!Notify("WATCHDOG=1")) return false;
  last_watchdog_ = now;
  watchdog_sent_ = true;
  return true;
}

}  // namespace swarm
