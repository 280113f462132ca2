// GpiodSync against the real libgpiod: the machine has no GPIO chip, so these are its open
// errors, and the edge classification through EdgeBurstDetector (the same code FakeSync runs in
// test_fake_sync). The edge path itself (request, wait, read, timestamps, bursts, errors) runs
// against a scripted libgpiod in gpiod_sync_edges_test.cpp.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "contourd/io/gpiod_sync.hpp"

namespace contourd::io {
namespace {

constexpr util::Nanos ms = 1'000'000;

std::string open_error(const std::string& chip, unsigned line) {
  GpioSyncOptions c;
  c.chip = chip;
  c.line = line;
  util::Result<std::unique_ptr<GpiodSync>> result = GpiodSync::open(c, 0.150);
  if (!result.ok()) return result.error();
  ADD_FAILURE() << "GPIO chip '" << chip << "' opened; this test needs it not to exist";
  return "";
}

TEST(GpiodSync, NonexistentChipByNameGivesOneClearMessage) {
  EXPECT_EQ(open_error("contourd-no-such-chip", 3),
            "sync.gpio.chip: cannot open GPIO chip 'contourd-no-such-chip': No such file or "
            "directory (expected a chip name like gpiochip0, a path like /dev/gpiochip0, a label "
            "or a number)");
}

TEST(GpiodSync, NonexistentChipByPathAndByNumber) {
  const std::string tail =
      ": No such file or directory (expected a chip name like gpiochip0, a path like "
      "/dev/gpiochip0, a label or a number)";
  EXPECT_EQ(open_error("/dev/gpiochip97", 0),
            "sync.gpio.chip: cannot open GPIO chip '/dev/gpiochip97'" + tail);
  EXPECT_EQ(open_error("97", 0), "sync.gpio.chip: cannot open GPIO chip '97'" + tail);
}

TEST(GpiodSync, ALineBeyondWhatAChipCanHaveIsRefusedBeforeTheChipIsOpened) {
  EXPECT_EQ(open_error("contourd-no-such-chip", max_gpio_line + 1),
            "sync.gpio.line: 65535; allowed: 0 .. 65534");
  EXPECT_THAT(open_error("contourd-no-such-chip", max_gpio_line),
              ::testing::StartsWith("sync.gpio.chip: cannot open"));
}

TEST(SyncMinEdgeInterval, DefaultsToHalfThePeriod) {
  EXPECT_EQ(sync_min_edge_interval_ns(0.0, 0.150), 75 * ms);
  EXPECT_EQ(sync_min_edge_interval_ns(0.0, 0.004), 2 * ms);
  EXPECT_EQ(sync_min_edge_interval_ns(0.020, 0.150), 20 * ms);
}

TEST(EdgeBurstDetector, SingleEdgesAPeriodApartAreCleanSyncs) {
  EdgeBurstDetector d(75 * ms);
  for (util::Nanos k = 0; k < 4; ++k) {
    const util::Nanos t = 1000 * ms + k * 150 * ms;
    const SyncEvent e = d.classify(&t, 1);
    EXPECT_EQ(e.status, SyncStatus::ok);
    EXPECT_EQ(e.events, 1u);
    EXPECT_EQ(e.t_ns, t);
  }
  EXPECT_EQ(d.missed_edges(), 0u);
}

TEST(EdgeBurstDetector, EdgesCloserThanTheIntervalAreABurst) {
  EdgeBurstDetector d(75 * ms);
  const util::Nanos t[3] = {1000 * ms, 1000 * ms + 200'000, 1000 * ms + 400'000};
  const SyncEvent e = d.classify(t, 3);
  EXPECT_EQ(e.events, 3u);
  EXPECT_EQ(e.t_ns, t[2]);
  EXPECT_EQ(d.missed_edges(), 0u);
}

TEST(EdgeBurstDetector, ExactlyTheIntervalApartIsNotABurst) {
  EdgeBurstDetector d(75 * ms);
  const util::Nanos a = 0;
  const util::Nanos b = 75 * ms;
  EXPECT_EQ(d.classify(&a, 1).events, 1u);
  EXPECT_EQ(d.classify(&b, 1).events, 1u);
  const util::Nanos c = b + 75 * ms - 1;
  EXPECT_EQ(d.classify(&c, 1).events, 2u);
}

TEST(EdgeBurstDetector, ABounceJustAfterThePreviousWaitsEdgeIsABurst) {
  EdgeBurstDetector d(75 * ms);
  const util::Nanos first = 500 * ms;
  const util::Nanos bounce = first + 3 * ms;
  EXPECT_EQ(d.classify(&first, 1).events, 1u);
  const SyncEvent e = d.classify(&bounce, 1);
  EXPECT_EQ(e.events, 2u);
  EXPECT_EQ(e.t_ns, bounce);
}

TEST(EdgeBurstDetector, SyncsQueuedForALateCallerAreMissedNotABurst) {
  EdgeBurstDetector d(75 * ms);
  const util::Nanos t[3] = {0, 150 * ms, 150 * ms + 1 * ms};  // sync, sync, bounce of the second
  const SyncEvent e = d.classify(t, 3);
  EXPECT_EQ(e.events, 2u);
  EXPECT_EQ(e.t_ns, t[2]);
  EXPECT_EQ(d.missed_edges(), 1u);
}

}  // namespace
}  // namespace contourd::io
