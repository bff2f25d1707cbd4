#include "common/process/sd_notify.h"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "common/process/flags.h"

namespace swarm {

SdNotifier::SdNotifier(std::string socket_path, std::chrono::microseconds watchdog_interval)
    : watchdog_interval_(watchdog_interval.count() > 0 ? watchdog_interval
                                                        : std::chrono::microseconds(0)) {
  if (socket_path.empty()) return;
  if (socket_path[0] != '/' && socket_path[0] != '@') {
    // systemd also knows vsock: addresses (VMs); a robot's agent never runs under one.
    error_ = "NOTIFY_SOCKET '" + socket_path + "' is neither a path nor an abstract '@' name";
    return;
  }
  sockaddr_un probe{};
  if (socket_path.size() > sizeof(probe.sun_path)) {
    error_ = "NOTIFY_SOCKET is longer than a unix socket address (" +
             std::to_string(sizeof(probe.sun_path)) + " bytes)";
    return;
  }
  address_ = std::move(socket_path);
  if (address_[0] == '@') address_[0] = '\0';
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) error_ = std::string("NOTIFY_SOCKET: socket(): ") + std::strerror(errno);
}

SdNotifier::~SdNotifier() { Close(); }

SdNotifier::SdNotifier(SdNotifier&& other) noexcept { *this = std::move(other); }

SdNotifier& SdNotifier::operator=(SdNotifier&& other) noexcept {
  if (this != &other) {
    Close();
    fd_ = std::exchange(other.fd_, -1);
    address_ = std::move(other.address_);
    watchdog_interval_ = other.watchdog_interval_;
    last_watchdog_ = other.last_watchdog_;
    watchdog_sent_ = other.watchdog_sent_;
    error_ = std::move(other.error_);
  }
  return *this;
}

void SdNotifier::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

SdNotifier SdNotifier::FromEnvironment() {
  const char* socket_path = std::getenv("NOTIFY_SOCKET");
  std::string watchdog_error;
  std::chrono::microseconds watchdog(0);
  if (const char* usec = std::getenv("WATCHDOG_USEC")) {
    uint64_t value = 0;
    if (ParseUint64(usec, &value) && value > 0) {
      watchdog = std::chrono::microseconds(static_cast<int64_t>(value));
    } else {
      watchdog_error = std::string("WATCHDOG_USEC '") + usec + "' is not a positive integer";
    }
    // systemd sets WATCHDOG_PID for the main process; a child that inherited the variables
    // must not ping on its parent's behalf.
    if (const char* pid = std::getenv("WATCHDOG_PID")) {
      uint64_t watchdog_pid = 0;
      if (!ParseUint64(pid, &watchdog_pid) || watchdog_pid != static_cast<uint64_t>(::getpid())) {
        watchdog = std::chrono::microseconds(0);
      }
    }
  }
  SdNotifier notifier(socket_path != nullptr ? socket_path : "", watchdog);
  if (notifier.error_.empty()) notifier.error_ = watchdog_error;
  return notifier;
}

bool SdNotifier::Notify(std::string_view state) {
  if (fd_ < 0) return false;
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, address_.data(), address_.size());
  // Abstract names are exactly their bytes (no terminator); paths may omit the NUL too.
  const auto length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address_.size());
  const ssize_t sent = ::sendto(fd_, state.data(), state.size(), MSG_NOSIGNAL,
                                reinterpret_cast<const sockaddr*>(&address), length);
  return sent == static_cast<ssize_t>(state.size());
}

bool SdNotifier::KeepAlive(Clock::time_point now) {
  if (fd_ < 0 || watchdog_interval_.count() == 0) return false;
  if (watchdog_sent_ && now - last_watchdog_ < watchdog_interval_ / 2) return false;
  if (!Notify("WATCHDOG=1")) return false;
  last_watchdog_ = now;
  watchdog_sent_ = true;
  return true;
}

}  // namespace swarm
