// The real GpiodSync against a scripted libgpiod (scripted_libgpiod.hpp, linked in place of the
// library): the request, the wait with its deadline and signals, the read of every pending
// event, the kernel timestamps, bursts, more events than one read takes, errors and a vanished
// chip, and the clean-up. gpiod_sync_test.cpp runs the real library's open errors.
#include <gtest/gtest.h>

#include <cerrno>
#include <memory>
#include <string>

#include "contourd/io/gpiod_sync.hpp"
#include "scripted_libgpiod.hpp"

namespace contourd::io {
namespace {

namespace lg = fakes::libgpiod;
constexpr util::Nanos us = 1'000;
constexpr util::Nanos ms = 1'000'000;

class GpiodSyncEdges : public ::testing::Test {
 protected:
  void SetUp() override { lg::reset(); }

  std::unique_ptr<GpiodSync> open(unsigned line = 3, double period_s = 0.150,
                                  double min_interval_s = 0.0) {
    GpioSyncOptions o;
    o.chip = "gpiochip0";
    o.line = line;
    o.min_interval_s = min_interval_s;
    util::Result<std::unique_ptr<GpiodSync>> opened = GpiodSync::open(o, period_s);
    EXPECT_TRUE(opened.ok()) << opened.error();
    return opened.ok() ? opened.take() : nullptr;
  }

  std::string open_error(unsigned line) {
    GpioSyncOptions o;
    o.chip = "gpiochip0";
    o.line = line;
    util::Result<std::unique_ptr<GpiodSync>> opened = GpiodSync::open(o, 0.150);
    EXPECT_FALSE(opened.ok());
    return opened.ok() ? "" : opened.error();
  }
};

TEST_F(GpiodSyncEdges, RequestsRisingEdgesOnTheLineAsContourd) {
  const auto sync = open(5);
  ASSERT_TRUE(sync);
  EXPECT_EQ(lg::seen().requested_line, 5u);
  EXPECT_EQ(lg::seen().consumer, "contourd");
}

TEST_F(GpiodSyncEdges, AnEdgeCarriesItsKernelTimestampNotTheWakeUpTime) {
  const auto sync = open();
  ASSERT_TRUE(sync);
  const util::Nanos edge = util::monotonic_now_ns() - 3 * ms;  // the edge came 3 ms ago
  lg::script().edges_ns = {edge};
  const SyncEvent e = sync->wait(util::monotonic_now_ns() + 1000 * ms);
  ASSERT_EQ(e.status, SyncStatus::ok) << e.error;
  EXPECT_EQ(e.events, 1u);
  EXPECT_EQ(e.t_ns, edge);
  EXPECT_EQ(lg::seen().last_read_max, 16u) << "one read takes everything the kernel keeps";
}

TEST_F(GpiodSyncEdges, NoEdgeUntilTheDeadlineIsATimeout) {
  const auto sync = open();
  ASSERT_TRUE(sync);
  const util::Nanos deadline = util::monotonic_now_ns() + 20 * ms;
  const SyncEvent e = sync->wait(deadline);
  EXPECT_EQ(e.status, SyncStatus::timeout);
  EXPECT_EQ(e.events, 0u);
  ASSERT_EQ(lg::seen().timeouts_ns.size(), 1u);
  EXPECT_LE(lg::seen().timeouts_ns[0], 20 * ms);
  EXPECT_GT(lg::seen().timeouts_ns[0], 0);
  EXPECT_EQ(lg::seen().reads, 0);
  // A deadline already past waits not at all.
  sync->wait(util::monotonic_now_ns() - 5 * ms);
  EXPECT_EQ(lg::seen().timeouts_ns.back(), 0);
}

TEST_F(GpiodSyncEdges, ASignalDuringTheWaitWaitsAgainForWhatIsLeft) {
  const auto sync = open();
  ASSERT_TRUE(sync);
  lg::script().interrupts = 2;
  lg::script().edges_ns = {util::monotonic_now_ns()};
  const SyncEvent e = sync->wait(util::monotonic_now_ns() + 500 * ms);
  ASSERT_EQ(e.status, SyncStatus::ok) << e.error;
  EXPECT_EQ(lg::seen().waits, 3);
  // Each retry asks for the rest of the same deadline, never more.
  for (std::size_t i = 1; i < lg::seen().timeouts_ns.size(); ++i) {
    EXPECT_LE(lg::seen().timeouts_ns[i], lg::seen().timeouts_ns[i - 1]);
  }
}

TEST_F(GpiodSyncEdges, EdgesCloserThanHalfAPeriodAreABurst) {
  const auto sync = open();
  ASSERT_TRUE(sync);
  const util::Nanos t0 = 10'000 * ms;
  lg::script().edges_ns = {t0, t0 + 100 * us, t0 + 200 * us};  // a bouncing contact
  const SyncEvent e = sync->wait(util::monotonic_now_ns() + 100 * ms);
  ASSERT_EQ(e.status, SyncStatus::ok);
  EXPECT_EQ(e.events, 3u);
  EXPECT_EQ(e.t_ns, t0 + 200 * us);
  // The next clean edge a period later is one sync again.
  lg::script().edges_ns = {t0 + 150 * ms};
  EXPECT_EQ(sync->wait(util::monotonic_now_ns() + 100 * ms).events, 1u);
  EXPECT_EQ(sync->missed_edges(), 0u);
}

TEST_F(GpiodSyncEdges, SyncsThatQueuedWhileTheCycleWasLateAreMissedNotABurst) {
  const auto sync = open();
  ASSERT_TRUE(sync);
  const util::Nanos t0 = 10'000 * ms;
  lg::script().edges_ns = {t0, t0 + 150 * ms, t0 + 300 * ms};
  const SyncEvent e = sync->wait(util::monotonic_now_ns() + 100 * ms);
  ASSERT_EQ(e.status, SyncStatus::ok);
  EXPECT_EQ(e.events, 1u);
  EXPECT_EQ(e.t_ns, t0 + 300 * ms) << "the latest sync";
  EXPECT_EQ(sync->missed_edges(), 2u);
}

TEST_F(GpiodSyncEdges, MoreEdgesThanOneReadTakesComeInTheNextWait) {
  const auto sync = open(3, 0.004);
  ASSERT_TRUE(sync);
  const util::Nanos t0 = 10'000 * ms;
  for (int i = 0; i < 20; ++i) lg::script().edges_ns.push_back(t0 + i * 10 * us);
  const SyncEvent first = sync->wait(util::monotonic_now_ns() + 100 * ms);
  EXPECT_EQ(first.events, 16u);
  EXPECT_EQ(first.t_ns, t0 + 15 * 10 * us);
  const SyncEvent rest = sync->wait(util::monotonic_now_ns() + 100 * ms);
  EXPECT_GT(rest.events, 1u) << "still the same burst: 10 us after the last one read";
  EXPECT_EQ(rest.t_ns, t0 + 19 * 10 * us);
}

TEST_F(GpiodSyncEdges, AVanishedChipIsAnErrorThatSaysSo) {
  const auto sync = open();
  ASSERT_TRUE(sync);
  lg::script().wait_errno = ENODEV;
  const SyncEvent e = sync->wait(util::monotonic_now_ns() + 100 * ms);
  EXPECT_EQ(e.status, SyncStatus::error);
  EXPECT_STREQ(e.error,
               "gpio: waiting for a line event failed: the GPIO chip is gone (No such device)");
}

TEST_F(GpiodSyncEdges, AFailedReadIsAnError) {
  const auto sync = open();
  ASSERT_TRUE(sync);
  lg::script().edges_ns = {util::monotonic_now_ns()};
  lg::script().read_errno = EIO;
  const SyncEvent e = sync->wait(util::monotonic_now_ns() + 100 * ms);
  EXPECT_EQ(e.status, SyncStatus::error);
  EXPECT_STREQ(e.error, "gpio: reading line events failed: Input/output error");
}

TEST_F(GpiodSyncEdges, ABusyLineOrAMissingLineIsRefusedAndTheChipClosed) {
  lg::script().request_errno = EBUSY;
  EXPECT_EQ(open_error(2),
            "sync.gpio: cannot request rising-edge events on GPIO chip 'gpiochip0' line 2 as "
            "\"contourd\": Device or resource busy");
  EXPECT_EQ(lg::seen().closed, 1);
  lg::reset();
  EXPECT_EQ(open_error(8),
            "sync.gpio.line: GPIO chip 'gpiochip0' has no line 8 (it has 8 lines, "
            "0..7)");
  EXPECT_EQ(lg::seen().closed, 1);
}

TEST_F(GpiodSyncEdges, ClosingReleasesTheLineAndClosesTheChip) {
  {
    const auto sync = open();
    ASSERT_TRUE(sync);
    EXPECT_EQ(lg::seen().released, 0);
  }
  EXPECT_EQ(lg::seen().released, 1);
  EXPECT_EQ(lg::seen().closed, 1);
}

}  // namespace
}  // namespace contourd::io
