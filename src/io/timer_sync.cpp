#include "contourd/io/timer_sync.hpp"

#include <memory>
#include <string>

namespace contourd::io {

util::Result<std::unique_ptr<TimerSync>> TimerSync::open(double period_s,
                                                         util::Nanos first_tick_ns) {
  const util::Nanos period_ns = util::seconds_to_ns(period_s);
  if (!(period_ns > 0)) {
    return util::fail("sync.source: timer: period " + std::to_string(period_s) +
                      " s must be positive");
  }
  return std::unique_ptr<TimerSync>(new TimerSync(period_ns, first_tick_ns));
}

SyncEvent TimerSync::wait(util::Nanos deadline_ns) {
  const util::Nanos now = util::monotonic_now_ns();
  // Late by one or more whole periods: the ticks in between are gone; catch up to the most
  // recent one instead of returning a string of stale ticks back to back.
  if (now - next_tick_ns_ >= period_ns_) {
    const util::Nanos missed = (now - next_tick_ns_) / period_ns_;
    next_tick_ns_ += missed * period_ns_;
    missed_ticks_ += static_cast<std::uint64_t>(missed);
  }
  if (next_tick_ns_ > deadline_ns) {
    util::sleep_until_ns(deadline_ns);
    return SyncEvent{SyncStatus::timeout, 0, 0, ""};
  }
  util::sleep_until_ns(next_tick_ns_);
  const SyncEvent tick{SyncStatus::ok, next_tick_ns_, 1, ""};
  next_tick_ns_ += period_ns_;
  return tick;
}

}  // namespace contourd::io
