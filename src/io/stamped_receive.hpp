#pragma once
// Reading a socket together with the kernel's receive time of the data (SO_TIMESTAMPING, the
// software RX stamp taken as the packet reached the network stack), converted to
// CLOCK_MONOTONIC: a status frame is stamped when it reached this host, not when the cycle woke
// up to read it, so the sync-to-command figure includes the wake-up.
#include <sys/socket.h>

#include <cstddef>

#include "contourd/util/time.hpp"

namespace contourd::io {

/// Asks the kernel to stamp received data on `fd`; false (errno set) when it refuses, and reads
/// then carry no stamp.
bool enable_receive_timestamps(int fd);

struct StampedRead {
  long bytes = 0;               ///< > 0 read, 0 end of stream, < 0 error (see `error`)
  int error = 0;                ///< errno of a failed read (EAGAIN: nothing to read)
  util::Nanos received_ns = 0;  ///< CLOCK_MONOTONIC receive time of the newest data, 0 if none
};

/// One non-blocking recvmsg into `buf`. `now_ns` (CLOCK_MONOTONIC, taken just before) bounds the
/// converted stamp: a stamp after it or more than a second before it (the wall clock stepped
/// between the two readings) is dropped rather than trusted. `from` (a datagram socket's): the
/// sender's address, `*from_len` its length.
StampedRead receive_stamped(int fd, std::byte* buf, std::size_t len, util::Nanos now_ns,
                            sockaddr_storage* from = nullptr, socklen_t* from_len = nullptr);

/// CLOCK_REALTIME `stamp` on the monotonic time line, with the two clocks' offset now; 0 when
/// the result is not within [now_ns - 1 s, now_ns].
util::Nanos realtime_stamp_to_monotonic_ns(const timespec& stamp, util::Nanos now_ns);

}  // namespace contourd::io
