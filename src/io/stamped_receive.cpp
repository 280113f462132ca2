#include "stamped_receive.hpp"

#include <linux/errqueue.h>
#include <linux/net_tstamp.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace contourd::io {
namespace {

constexpr util::Nanos stamp_plausible_ns = 1'000'000'000;

util::Nanos to_ns(const timespec& t) {
  return static_cast<util::Nanos>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

}  // namespace

bool enable_receive_timestamps(int fd) {
  const int flags = SOF_TIMESTAMPING_RX_SOFTWARE | SOF_TIMESTAMPING_SOFTWARE;
  return setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPING, &flags, sizeof flags) == 0;
}

util::Nanos realtime_stamp_to_monotonic_ns(const timespec& stamp, util::Nanos now_ns) {
  if (stamp.tv_sec == 0 && stamp.tv_nsec == 0) return 0;
  // Both clocks through the vDSO: no system call. Their offset moves only when the wall clock is
  // stepped or slewed, by far less than a cycle between here and the stamp.
  timespec realtime{};
  timespec monotonic{};
  clock_gettime(CLOCK_REALTIME, &realtime);
  clock_gettime(CLOCK_MONOTONIC, &monotonic);
  const util::Nanos t = to_ns(stamp) - (to_ns(realtime) - to_ns(monotonic));
  if (t > now_ns || t < now_ns - stamp_plausible_ns) return 0;
  return t;
}

StampedRead receive_stamped(int fd, std::byte* buf, std::size_t len, util::Nanos now_ns,
                            sockaddr_storage* from, socklen_t* from_len) {
  iovec iov{buf, len};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(scm_timestamping))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  if (from != nullptr) {
    msg.msg_name = from;
    msg.msg_namelen = sizeof(sockaddr_storage);
  }
  StampedRead out;
  out.bytes = ::recvmsg(fd, &msg, MSG_DONTWAIT);
  if (out.bytes < 0) {
    out.error = errno;
    return out;
  }
  if (from_len != nullptr) *from_len = msg.msg_namelen;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPING) {
      scm_timestamping stamps{};
      std::memcpy(&stamps, CMSG_DATA(c), sizeof stamps);
      out.received_ns = realtime_stamp_to_monotonic_ns(stamps.ts[0], now_ns);
    }
  }
  return out;
}

}  // namespace contourd::io
