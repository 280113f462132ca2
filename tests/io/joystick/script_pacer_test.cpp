// The script pump's pacing, without SDL or threads: locked onto the cycle's hand-overs, short
// steps while one is overdue, the poll period when the cycle has stopped.
#include <gtest/gtest.h>

#include "script_pacer.hpp"

namespace contourd::io {
namespace {

constexpr util::Nanos ms = 1'000'000;

TEST(ScriptPacer, PollsAtThePeriodUntilItHasSeenTwoHandOvers) {
  ScriptPacer pacer(20 * ms);
  EXPECT_EQ(pacer.next_wake_ns(1000 * ms, false, 0), 1020 * ms);
  EXPECT_EQ(pacer.next_wake_ns(1001 * ms, true, 1000 * ms), 1021 * ms);  // one: no rhythm yet
}

TEST(ScriptPacer, SleepsUntilJustAfterTheNextHandOverIsDue) {
  ScriptPacer pacer(20 * ms);  // looks 5 ms after the due time
  pacer.next_wake_ns(1001 * ms, true, 1000 * ms);
  // 150 ms cycles: played 1 ms after the hand-over at 1150, the next is due at 1300.
  EXPECT_EQ(pacer.next_wake_ns(1151 * ms, true, 1150 * ms), 1305 * ms);
  // Woken early (a command for the pump): the same target.
  EXPECT_EQ(pacer.next_wake_ns(1200 * ms, false, 1150 * ms), 1305 * ms);
}

TEST(ScriptPacer, LooksInShortStepsWhileAHandOverIsOverdue) {
  ScriptPacer pacer(20 * ms);
  pacer.next_wake_ns(1001 * ms, true, 1000 * ms);
  pacer.next_wake_ns(1151 * ms, true, 1150 * ms);
  EXPECT_EQ(pacer.next_wake_ns(1305 * ms, false, 1150 * ms), 1310 * ms);
  EXPECT_EQ(pacer.next_wake_ns(1440 * ms, false, 1150 * ms), 1445 * ms);
  // Two cycles without a hand-over: the cycle has stopped, back to the poll period.
  EXPECT_EQ(pacer.next_wake_ns(1451 * ms, false, 1150 * ms), 1471 * ms);
}

TEST(ScriptPacer, OneLateCycleDoesNotPushTheTargetPastTheNext) {
  ScriptPacer pacer(20 * ms);
  pacer.next_wake_ns(1001 * ms, true, 1000 * ms);
  pacer.next_wake_ns(1151 * ms, true, 1150 * ms);
  pacer.next_wake_ns(1401 * ms, true, 1400 * ms);  // 250 ms: a missed sync
  // Still the shortest interval seen, 150 ms: due at 1550.
  EXPECT_EQ(pacer.next_wake_ns(1401 * ms, false, 1400 * ms), 1555 * ms);
}

}  // namespace
}  // namespace contourd::io
