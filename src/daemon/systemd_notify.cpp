#include "systemd_notify.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace contourd::daemon {

util::Result<std::optional<NotifySocket>> NotifySocket::from_environment() {
  const char* env = std::getenv("NOTIFY_SOCKET");
  if (env == nullptr || *env == '\0') return std::optional<NotifySocket>();
  util::Result<NotifySocket> s = open(env);
  if (!s.ok()) {
    return util::fail("NOTIFY_SOCKET=" + std::string(env) + ": " + s.error() +
                      "; not notifying systemd");
  }
  return std::optional<NotifySocket>(s.take());
}

util::Result<NotifySocket> NotifySocket::open(std::string_view address) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (address.empty() || (address[0] != '/' && address[0] != '@')) {
    return util::fail("not an absolute path or an @abstract name");
  }
  if (address.size() >= sizeof addr.sun_path) {
    return util::fail("longer than " + std::to_string(sizeof addr.sun_path - 1) + " characters");
  }
  std::memcpy(addr.sun_path, address.data(), address.size());
  if (address[0] == '@') addr.sun_path[0] = '\0';  // the abstract namespace
  // An abstract name is exactly its bytes; a path ends at its terminating zero.
  const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address.size() +
                                          (address[0] == '/' ? 1 : 0));
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return util::fail(std::string("socket: ") + std::strerror(errno));
  return NotifySocket(fd, addr, len, std::string(address));
}

NotifySocket::NotifySocket(NotifySocket&& other) noexcept
    : fd_(other.fd_), addr_(other.addr_), len_(other.len_), text_(std::move(other.text_)) {
  other.fd_ = -1;
}

NotifySocket& NotifySocket::operator=(NotifySocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    addr_ = other.addr_;
    len_ = other.len_;
    text_ = std::move(other.text_);
    other.fd_ = -1;
  }
  return *this;
}

NotifySocket::~NotifySocket() {
  if (fd_ >= 0) ::close(fd_);
}

bool NotifySocket::send(std::string_view message) const {
  const ssize_t n = ::sendto(fd_, message.data(), message.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&addr_), len_);
  return n == static_cast<ssize_t>(message.size());
}

util::Result<std::optional<std::chrono::microseconds>> watchdog_interval_from_environment() {
  using Interval = std::optional<std::chrono::microseconds>;
  const char* usec = std::getenv("WATCHDOG_USEC");
  if (usec == nullptr || *usec == '\0') return Interval();
  if (const char* pid = std::getenv("WATCHDOG_PID"); pid != nullptr && *pid != '\0') {
    char* end = nullptr;
    const long long p = std::strtoll(pid, &end, 10);
    if (end == pid || *end != '\0') {
      return util::fail("WATCHDOG_PID=" + std::string(pid) + " is not a process id; no watchdog");
    }
    if (p != static_cast<long long>(::getpid())) return Interval();  // meant for another
  }
  char* end = nullptr;
  errno = 0;
  const unsigned long long us = std::strtoull(usec, &end, 10);
  if (end == usec || *end != '\0' || errno != 0 || us == 0 || usec[0] == '-') {
    return util::fail("WATCHDOG_USEC=" + std::string(usec) +
                      " is not a positive number of microseconds; no watchdog");
  }
  return Interval(std::chrono::microseconds(static_cast<std::int64_t>(us)));
}

}  // namespace contourd::daemon
