#pragma once
// FakeNotifySocket: what systemd listens on for a Type=notify service ($NOTIFY_SOCKET), as a
// real AF_UNIX datagram socket. Every datagram is kept with the time it arrived; tests ask for
// messages that carry a given "KEY=value" line.
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace contourd::fakes {

class FakeNotifySocket {
 public:
  using Clock = std::chrono::steady_clock;
  struct Message {
    Clock::time_point at;
    std::string text;
    /// Whether one of its lines starts with `line` ("READY=1", "STATUS=state ready").
    bool has(const std::string& line) const {
      std::size_t start = 0;
      while (start <= text.size()) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        const std::string l = text.substr(start, end - start);
        if (l.rfind(line, 0) == 0) return true;
        start = end + 1;
      }
      return false;
    }
    std::string value(const std::string& key) const {  // "STATUS" -> its text
      const std::size_t at = text.find(key + "=");
      if (at == std::string::npos || (at > 0 && text[at - 1] != '\n')) return {};
      const std::size_t from = at + key.size() + 1;
      return text.substr(from, text.find('\n', from) - from);
    }
  };

  /// Binds `address`: a path, or "@name" for the abstract namespace.
  explicit FakeNotifySocket(std::string address) : address_(std::move(address)) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::memcpy(a.sun_path, address_.data(), address_.size());
    if (address_[0] == '@') a.sun_path[0] = '\0';
    const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address_.size() +
                                            (address_[0] == '@' ? 0 : 1));
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&a), len) != 0) {
      throw std::runtime_error("FakeNotifySocket: cannot bind " + address_);
    }
    thread_ = std::thread([this] { receive(); });
  }
  ~FakeNotifySocket() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
    if (address_[0] == '/') ::unlink(address_.c_str());
  }
  FakeNotifySocket(const FakeNotifySocket&) = delete;
  FakeNotifySocket& operator=(const FakeNotifySocket&) = delete;

  const std::string& address() const { return address_; }

  std::vector<Message> messages() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }
  /// Messages with `line` that arrived at or after `since`.
  std::vector<Message> with(const std::string& line, Clock::time_point since = {}) const {
    std::vector<Message> out;
    for (const Message& m : messages()) {
      if (m.at >= since && m.has(line)) out.push_back(m);
    }
    return out;
  }
  /// Waits until a message with `line` has arrived at or after `since`.
  bool wait_for(const std::string& line, std::chrono::milliseconds timeout,
                Clock::time_point since = {}) const {
    const auto until = Clock::now() + timeout;
    while (Clock::now() < until) {
      if (!with(line, since).empty()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return !with(line, since).empty();
  }

 private:
  void receive() {
    char buf[4096];
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n < 0) continue;
      const std::lock_guard<std::mutex> lock(mutex_);
      messages_.push_back({Clock::now(), std::string(buf, static_cast<std::size_t>(n))});
    }
  }

  std::string address_;
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::vector<Message> messages_;
  std::thread thread_;
};

}  // namespace contourd::fakes
