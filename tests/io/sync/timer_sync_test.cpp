// TimerSync: the tick schedule, timeouts and catching up after a late caller. Only orderings are
// asserted (a wait never returns before its tick or deadline), never latencies.
#include <gtest/gtest.h>

#include <memory>

#include <stdexcept>

#include "contourd/io/timer_sync.hpp"

namespace contourd::io {
namespace {

constexpr util::Nanos ms = 1'000'000;
constexpr util::Nanos s = 1'000'000'000;

TEST(TimerSync, TicksOnAFixedScheduleNeverEarly) {
  const util::Nanos first = util::monotonic_now_ns() + 2 * ms;
  const std::unique_ptr<TimerSync> owned = TimerSync::open(0.002, first).take();
  ASSERT_TRUE(owned);
  TimerSync& sync = *owned;
  EXPECT_STREQ(sync.name(), "timer");
  EXPECT_EQ(sync.period_ns(), 2 * ms);
  // A busy machine may keep this thread from waiting in time for a tick: then the timer skips
  // to the latest tick and counts the ones it skipped, and the schedule still holds. What must
  // never happen: a tick off the schedule, a wake-up before the tick, a skip not counted.
  util::Nanos expected = first;
  for (int k = 0; k < 5; ++k) {
    const std::uint64_t missed_before = sync.missed_ticks();
    const SyncEvent e = sync.wait(util::monotonic_now_ns() + 10 * s);
    ASSERT_EQ(e.status, SyncStatus::ok);
    EXPECT_EQ(e.events, 1u);
    expected += static_cast<util::Nanos>(sync.missed_ticks() - missed_before) * 2 * ms;
    EXPECT_EQ(e.t_ns, expected) << "the schedule, not the wake-up time: no drift";
    EXPECT_GE(util::monotonic_now_ns(), e.t_ns);
    expected += 2 * ms;
  }
}

TEST(TimerSync, TickAfterTheDeadlineIsATimeoutAndStaysPending) {
  const util::Nanos first = util::monotonic_now_ns() + 40 * ms;
  const std::unique_ptr<TimerSync> owned = TimerSync::open(0.040, first).take();
  ASSERT_TRUE(owned);
  TimerSync& sync = *owned;
  const util::Nanos deadline = util::monotonic_now_ns() + 5 * ms;
  const SyncEvent e = sync.wait(deadline);
  EXPECT_EQ(e.status, SyncStatus::timeout);
  EXPECT_EQ(e.events, 0u);
  EXPECT_GE(util::monotonic_now_ns(), deadline);  // it waited out the deadline
  EXPECT_EQ(sync.next_tick_ns(), first);

  const SyncEvent next = sync.wait(util::monotonic_now_ns() + 10 * s);
  ASSERT_EQ(next.status, SyncStatus::ok);
  EXPECT_EQ(next.t_ns, first);
  EXPECT_EQ(sync.missed_ticks(), 0u);
}

TEST(TimerSync, DeadlineAlreadyPastReturnsTimeoutAtOnce) {
  const std::unique_ptr<TimerSync> owned =
      TimerSync::open(1.0, util::monotonic_now_ns() + 1 * s).take();
  ASSERT_TRUE(owned);
  TimerSync& sync = *owned;
  const SyncEvent e = sync.wait(util::monotonic_now_ns() - 1 * ms);
  EXPECT_EQ(e.status, SyncStatus::timeout);
}

TEST(TimerSync, CallerLateByWholePeriodsSkipsTheMissedTicks) {
  // The schedule started 10.5 periods ago: ticks at first .. first + 9 s are gone, the one at
  // first + 10 s (half a period ago) is returned at once.
  const util::Nanos first = util::monotonic_now_ns() - 10 * s - s / 2;
  const std::unique_ptr<TimerSync> owned = TimerSync::open(1.0, first).take();
  ASSERT_TRUE(owned);
  TimerSync& sync = *owned;
  const SyncEvent e = sync.wait(util::monotonic_now_ns() + 10 * s);
  ASSERT_EQ(e.status, SyncStatus::ok);
  EXPECT_EQ(e.events, 1u);
  EXPECT_EQ(e.t_ns, first + 10 * s);
  EXPECT_EQ(sync.missed_ticks(), 10u);
  EXPECT_EQ(sync.next_tick_ns(), first + 11 * s);
}

TEST(TimerSync, CallerLateByLessThanAPeriodGetsThatTick) {
  const util::Nanos first = util::monotonic_now_ns() - s / 2;
  const std::unique_ptr<TimerSync> owned = TimerSync::open(1.0, first).take();
  ASSERT_TRUE(owned);
  TimerSync& sync = *owned;
  const SyncEvent e = sync.wait(util::monotonic_now_ns() + 10 * s);
  ASSERT_EQ(e.status, SyncStatus::ok);
  EXPECT_EQ(e.t_ns, first);
  EXPECT_EQ(sync.missed_ticks(), 0u);
}

TEST(TimerSync, RejectsANonPositivePeriod) {
  util::Result<std::unique_ptr<TimerSync>> zero = TimerSync::open(0.0);
  EXPECT_FALSE(zero.ok());
  EXPECT_EQ(zero.error(), "sync.source: timer: period 0.000000 s must be positive");
  EXPECT_FALSE(TimerSync::open(-0.004).ok());
}

}  // namespace
}  // namespace contourd::io
