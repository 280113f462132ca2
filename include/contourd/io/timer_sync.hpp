#pragma once
// The `timer` sync source: a free-running tick every period on CLOCK_MONOTONIC
// (clock_nanosleep with TIMER_ABSTIME, so ticks do not drift with the caller's own timing), for
// bench work without a robot.
#include <cstdint>
#include <memory>

#include "contourd/io/sync_source.hpp"
#include "contourd/util/result.hpp"
#include "contourd/util/time.hpp"

namespace contourd::io {

class TimerSync final : public SyncSource {
 public:
  /// Ticks at first_tick_ns, first_tick_ns + period, ...; fails unless period_s is a positive
  /// number of nanoseconds (the config loader guarantees that).
  static util::Result<std::unique_ptr<TimerSync>> open(
      double period_s, util::Nanos first_tick_ns = util::monotonic_now_ns());

  /// Sleeps until the next tick and returns it (events = 1, t_ns = the tick's scheduled time).
  /// A caller late by whole periods skips the ticks it missed (counted in missed_ticks()) and
  /// gets the most recent one at once. A tick later than deadline_ns: sleeps until the deadline
  /// and returns timeout; the tick stays pending.
  SyncEvent wait(util::Nanos deadline_ns) override;
  const char* name() const override { return "timer"; }

  std::uint64_t missed_ticks() const { return missed_ticks_; }
  util::Nanos period_ns() const { return period_ns_; }
  util::Nanos next_tick_ns() const { return next_tick_ns_; }

 private:
  TimerSync(util::Nanos period_ns, util::Nanos first_tick_ns)
      : period_ns_(period_ns), next_tick_ns_(first_tick_ns) {}

  util::Nanos period_ns_;
  util::Nanos next_tick_ns_;
  std::uint64_t missed_ticks_ = 0;
};

}  // namespace contourd::io
