#include "egm_endpoint.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace contourd::cell {
namespace {

constexpr std::size_t max_datagram = 65536;

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

}  // namespace

util::Result<std::unique_ptr<EgmEndpoint>> EgmEndpoint::open(std::uint16_t pc_port) {
  std::unique_ptr<EgmEndpoint> e(new EgmEndpoint());
  e->pc_port_ = pc_port;
  e->fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (e->fd_ < 0) return util::fail(std::string("EGM UDP socket: ") + std::strerror(errno));
  sockaddr_in a = loopback(0);
  if (::bind(e->fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    return util::fail(std::string("EGM UDP socket: bind 127.0.0.1: ") + std::strerror(errno));
  }
  socklen_t len = sizeof a;
  ::getsockname(e->fd_, reinterpret_cast<sockaddr*>(&a), &len);
  e->local_port_ = ntohs(a.sin_port);
  return e;
}

EgmEndpoint::~EgmEndpoint() {
  if (fd_ >= 0) ::close(fd_);
}

bool EgmEndpoint::send(std::span<const std::byte> bytes) {
  const sockaddr_in to = loopback(pc_port_);
  const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), 0,
                             reinterpret_cast<const sockaddr*>(&to), sizeof to);
  if (n != static_cast<ssize_t>(bytes.size())) {
    ++send_failures_;
    return false;
  }
  ++sent_;
  return true;
}

bool EgmEndpoint::wait(double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = timeout_s <= 0.0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1000.0));
  for (;;) {
    const int r = ::poll(&p, 1, ms);
    if (r < 0 && errno == EINTR) continue;
    return r > 0 && (p.revents & POLLIN) != 0;
  }
}

bool EgmEndpoint::receive(std::vector<std::byte>& out) {
  for (;;) {
    out.resize(max_datagram);
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n =
        ::recvfrom(fd_, out.data(), out.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) {
      if (errno == EINTR) continue;
      // EAGAIN: nothing waiting; ECONNREFUSED: an ICMP "port unreachable" for an earlier send
      // (the PC was not listening yet); either way no datagram now.
      out.clear();
      if (errno == ECONNREFUSED) continue;
      return false;
    }
    if (from.sin_addr.s_addr != htonl(INADDR_LOOPBACK) || ntohs(from.sin_port) != pc_port_) {
      ++foreign_;
      continue;
    }
    out.resize(static_cast<std::size_t>(n));
    return true;
  }
}

}  // namespace contourd::cell
