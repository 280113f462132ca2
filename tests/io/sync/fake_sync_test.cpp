// FakeSync: edges sent from another thread wake a genuinely blocking wait; silence times out;
// bursts and late callers are classified as GpiodSync classifies them.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "fake_sync.hpp"

namespace contourd::fakes {
namespace {

using io::SyncEvent;
using io::SyncStatus;

constexpr util::Nanos ms = 1'000'000;
constexpr util::Nanos s = 1'000'000'000;

TEST(FakeSync, SilenceTimesOutAtTheDeadline) {
  FakeSync sync(10 * ms);
  const util::Nanos deadline = util::monotonic_now_ns() + 20 * ms;
  const SyncEvent e = sync.wait(deadline);
  EXPECT_EQ(e.status, SyncStatus::timeout);
  EXPECT_EQ(e.events, 0u);
  EXPECT_GE(util::monotonic_now_ns(), deadline);
}

TEST(FakeSync, AnEdgeFromAnotherThreadWakesTheWait) {
  FakeSync sync(10 * ms);
  const util::Nanos start = util::monotonic_now_ns();
  std::thread robot([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    sync.pulse();
  });
  const SyncEvent e = sync.wait(util::monotonic_now_ns() + 10 * s);
  const util::Nanos returned = util::monotonic_now_ns();
  robot.join();
  ASSERT_EQ(e.status, SyncStatus::ok);
  EXPECT_EQ(e.events, 1u);
  EXPECT_GT(e.t_ns, start);
  EXPECT_LE(e.t_ns, returned);  // it returned because of the edge, not before it
  EXPECT_STREQ(sync.name(), "fake");
}

TEST(FakeSync, BurstGivesMoreThanOneEdge) {
  FakeSync sync(10 * ms);
  sync.burst(3, 100'000);
  const SyncEvent e = sync.wait(util::monotonic_now_ns() + 1 * s);
  ASSERT_EQ(e.status, SyncStatus::ok);
  EXPECT_EQ(e.events, 3u);
  EXPECT_EQ(sync.missed_edges(), 0u);
  // Everything pending was consumed: the line is quiet again.
  EXPECT_EQ(sync.wait(util::monotonic_now_ns() + 5 * ms).status, SyncStatus::timeout);
}

TEST(FakeSync, LateCallerSeesTheNewestSyncAndCountsTheMissedOne) {
  FakeSync sync(10 * ms);
  const util::Nanos t0 = util::monotonic_now_ns();
  sync.pulse_at(t0);
  sync.pulse_at(t0 + 20 * ms);
  const SyncEvent e = sync.wait(util::monotonic_now_ns() + 1 * s);
  ASSERT_EQ(e.status, SyncStatus::ok);
  EXPECT_EQ(e.events, 1u);
  EXPECT_EQ(e.t_ns, t0 + 20 * ms);
  EXPECT_EQ(sync.missed_edges(), 1u);
}

TEST(FakeSync, DoubleEdgeAcrossTwoWaitsIsABurst) {
  FakeSync sync(10 * ms);
  const util::Nanos t0 = util::monotonic_now_ns();
  sync.pulse_at(t0);
  EXPECT_EQ(sync.wait(util::monotonic_now_ns() + 1 * s).events, 1u);
  sync.pulse_at(t0 + 2 * ms);
  EXPECT_EQ(sync.wait(util::monotonic_now_ns() + 1 * s).events, 2u);
}

TEST(FakeSync, PeriodicPulsesThenSilence) {
  FakeSync sync(2 * ms);  // half the 4 ms period, as GpiodSync would use
  sync.start_pulsing(4 * ms);
  util::Nanos previous = 0;
  for (int k = 0; k < 5; ++k) {
    const SyncEvent e = sync.wait(util::monotonic_now_ns() + 10 * s);
    ASSERT_EQ(e.status, SyncStatus::ok);
    EXPECT_EQ(e.events, 1u);
    EXPECT_GT(e.t_ns, previous);
    previous = e.t_ns;
  }
  sync.stop_pulsing();
  // At most the edges sent since the last wait are still queued, and one wait takes them all.
  sync.wait(util::monotonic_now_ns() + 5 * ms);
  EXPECT_EQ(sync.wait(util::monotonic_now_ns() + 20 * ms).status, SyncStatus::timeout);
  EXPECT_GE(sync.edges_sent(), 5u);
}

TEST(FakeSync, InjectedErrorThenTheQueuedEdge) {
  FakeSync sync(10 * ms);
  sync.pulse();
  sync.fail_next("fake sync: line went away");
  const SyncEvent failed = sync.wait(util::monotonic_now_ns() + 1 * s);
  EXPECT_EQ(failed.status, SyncStatus::error);
  EXPECT_STREQ(failed.error, "fake sync: line went away");
  EXPECT_EQ(sync.wait(util::monotonic_now_ns() + 1 * s).status, SyncStatus::ok);
}

}  // namespace
}  // namespace contourd::fakes
