#pragma once
// systemd's notification protocol (sd_notify(3)), spoken directly: one datagram per message to
// the AF_UNIX socket named by $NOTIFY_SOCKET ("/path", or "@name" in the abstract namespace).
// Sends never block (MSG_DONTWAIT): a full socket drops the message, which systemd tolerates
// for STATUS and WATCHDOG (the next one follows).
#include <chrono>
#include <optional>
#include <string>
#include <string_view>

#include <sys/socket.h>
#include <sys/un.h>

#include "contourd/util/result.hpp"

namespace contourd::daemon {

class NotifySocket {
 public:
  /// The socket $NOTIFY_SOCKET names; nullopt when it is unset (not started by systemd). Fails
  /// when it is unusable: the daemon warns and runs without notifying.
  static util::Result<std::optional<NotifySocket>> from_environment();
  /// A socket at `address` ("/path" or "@abstract"); fails when it is malformed.
  static util::Result<NotifySocket> open(std::string_view address);

  NotifySocket(NotifySocket&& other) noexcept;
  NotifySocket& operator=(NotifySocket&& other) noexcept;
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;
  ~NotifySocket();

  /// One message ("READY=1", "STATUS=...", several "KEY=value" lines joined by '\n'); false if
  /// it was not sent (errno kept).
  bool send(std::string_view message) const;
  const std::string& address() const { return text_; }

 private:
  NotifySocket(int fd, const sockaddr_un& addr, socklen_t len, std::string text)
      : fd_(fd), addr_(addr), len_(len), text_(std::move(text)) {}
  int fd_ = -1;
  sockaddr_un addr_{};
  socklen_t len_ = 0;
  std::string text_;
};

/// The watchdog interval systemd asks for ($WATCHDOG_USEC, for this process if $WATCHDOG_PID
/// is set); nullopt when there is none. Fails on a malformed value: the daemon warns and runs
/// without a watchdog.
util::Result<std::optional<std::chrono::microseconds>> watchdog_interval_from_environment();

}  // namespace contourd::daemon
