// The daemon's systemd side without the daemon: ServiceNotifier against a fake NOTIFY_SOCKET
// (a real datagram socket), driven by a CycleProgress the test advances as a cycle would.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <thread>

#include "daemon_process.hpp"
#include "fake_notify_socket.hpp"
#include "service_notifier.hpp"

namespace contourd::daemon {
namespace {

using namespace std::chrono_literals;
using fakes::FakeNotifySocket;

/// A cycle's heartbeat from a thread of its own, every 10 ms while `beating`.
class FakeCycle {
 public:
  FakeCycle() {
    thread_ = std::thread([this] {
      while (!quit_) {
        if (beating_) progress.heartbeat.fetch_add(1);
        std::this_thread::sleep_for(10ms);
      }
    });
  }
  ~FakeCycle() {
    quit_ = true;
    thread_.join();
  }
  void beat(bool on) { beating_ = on; }
  runtime::CycleProgress progress;

 private:
  std::atomic<bool> beating_{true}, quit_{false};
  std::thread thread_;
};

NotifySocket socket_to(const FakeNotifySocket& fake) {
  util::Result<NotifySocket> s = NotifySocket::open(fake.address());
  EXPECT_TRUE(s.ok()) << s.error();
  return s.take();
}

NotifierOptions options(std::optional<std::chrono::microseconds> watchdog) {
  NotifierOptions o;
  o.period_s = 0.01;
  o.watchdog = watchdog;
  o.waiting_for = "the fake robot";
  return o;
}

class ServiceNotifierTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = fakes::make_temp_dir("contourd-notify"); }
  std::string dir_;
};

TEST_F(ServiceNotifierTest, ReadyOnlyOnceACycleRanOnASync) {
  FakeNotifySocket systemd(dir_ + "/notify");
  FakeCycle cycle;
  ServiceNotifier notifier(socket_to(systemd), cycle.progress, options(800ms));
  // Alive but not yet synced: watchdog and STATUS, no READY.
  ASSERT_TRUE(systemd.wait_for("WATCHDOG=1", 10s));
  ASSERT_TRUE(systemd.wait_for("STATUS=waiting for the first sync from the fake robot", 10s));
  EXPECT_TRUE(systemd.with("READY=1").empty());

  cycle.progress.state = runtime::State::ready;
  cycle.progress.synced_cycles = 1;
  ASSERT_TRUE(systemd.wait_for("READY=1", 10s));
  EXPECT_EQ(systemd.with("READY=1").size(), 1u);
  EXPECT_EQ(systemd.with("READY=1").front().value("STATUS"), "state ready, no fault");
}

TEST_F(ServiceNotifierTest, NoWatchdogOnceTheCycleHangsAndAgainWhenItGoesOn) {
  FakeNotifySocket systemd(dir_ + "/notify");
  FakeCycle cycle;
  cycle.progress.synced_cycles = 1;
  ServiceNotifier notifier(socket_to(systemd), cycle.progress, options(800ms));
  EXPECT_EQ(notifier.tick(), 200ms) << "a quarter of WatchdogSec";
  ASSERT_TRUE(systemd.wait_for("READY=1", 10s));
  ASSERT_TRUE(systemd.wait_for("WATCHDOG=1", 10s));

  cycle.beat(false);
  ASSERT_TRUE(systemd.wait_for("STATUS=cycle hung: no progress for", 10s));
  // Keep it hung for a few more ticks (the stall is reported on every one); nothing from the
  // first hung status on may feed the watchdog.
  const auto hung_ticks = [&] { return systemd.with("STATUS=cycle hung: no progress for"); };
  for (int i = 0; i < 1000 && hung_ticks().size() < 3; ++i) std::this_thread::sleep_for(10ms);
  const auto hung = hung_ticks();
  ASSERT_GE(hung.size(), 3u);
  const auto hung_from = hung.front().at;
  EXPECT_TRUE(systemd.with("WATCHDOG=1", hung_from).empty());
  EXPECT_NE(hung.back().value("STATUS").find("systemd will restart the service"),
            std::string::npos);

  const auto resumed_at = FakeNotifySocket::Clock::now();
  cycle.beat(true);
  ASSERT_TRUE(systemd.wait_for("WATCHDOG=1", 10s, resumed_at));
  ASSERT_TRUE(systemd.wait_for("STATUS=state waiting_for_robot, no fault", 10s, resumed_at));
}

TEST_F(ServiceNotifierTest, StatusNamesTheLatchedFault) {
  FakeNotifySocket systemd(dir_ + "/notify");
  FakeCycle cycle;
  cycle.progress.synced_cycles = 1;
  cycle.progress.state = runtime::State::running;
  ServiceNotifier notifier(socket_to(systemd), cycle.progress, options(800ms));
  ASSERT_TRUE(systemd.wait_for("STATUS=state running, no fault", 10s));
  cycle.progress.fault = runtime::Fault::sync_timeout;
  cycle.progress.state = runtime::State::fault;
  ASSERT_TRUE(systemd.wait_for("STATUS=state fault, fault sync_timeout latched", 10s));
  // Sent on change only: one message for each of the two states.
  EXPECT_EQ(systemd.with("STATUS=state running, no fault").size(), 1u);
}

TEST_F(ServiceNotifierTest, StopSaysStoppingAndThenNothing) {
  FakeNotifySocket systemd("@contourd-notify-test-" + std::to_string(::getpid()));
  FakeCycle cycle;
  cycle.progress.synced_cycles = 1;
  {
    ServiceNotifier notifier(socket_to(systemd), cycle.progress, options(800ms));
    ASSERT_TRUE(systemd.wait_for("WATCHDOG=1", 10s)) << "the abstract namespace works";
    notifier.stop();
  }
  ASSERT_TRUE(systemd.wait_for("STOPPING=1", 10s));
  std::this_thread::sleep_for(500ms);  // more than two ticks
  const auto all = systemd.messages();
  EXPECT_TRUE(all.back().has("STOPPING=1")) << "nothing after STOPPING";
}

TEST_F(ServiceNotifierTest, WithoutWatchdogOnlyStatus) {
  FakeNotifySocket systemd(dir_ + "/notify");
  FakeCycle cycle;
  cycle.progress.synced_cycles = 1;
  ServiceNotifier notifier(socket_to(systemd), cycle.progress, options(std::nullopt));
  ASSERT_TRUE(systemd.wait_for("READY=1", 10s));
  std::this_thread::sleep_for(3 * notifier.tick());
  EXPECT_TRUE(systemd.with("WATCHDOG=1").empty());
}

TEST(ServiceNotifierTick, AQuarterOfTheWatchdogUnlessTheCycleIsSlower) {
  FakeNotifySocket systemd(fakes::make_temp_dir("contourd-notify") + "/notify");
  runtime::CycleProgress progress;
  NotifierOptions o = options(5s);
  o.period_s = 0.150;
  {
    ServiceNotifier n(socket_to(systemd), progress, o);
    EXPECT_EQ(n.tick(), 1250ms);
    EXPECT_TRUE(n.warning().empty());
  }
  // 150 ms cycles need a tick of 3 periods; a 600 ms watchdog allows half of it, with a warning.
  o.watchdog = 600ms;
  ServiceNotifier n(socket_to(systemd), progress, o);
  EXPECT_EQ(n.tick(), 300ms);
  EXPECT_EQ(n.warning(),
            "WatchdogSec=0.6 s is short for a 150 ms cycle: a late cycle may be taken for a hung "
            "one; set it to at least 0.9 s");
}

TEST(SystemdEnvironment, NotifySocketAndWatchdogAreParsedOrRefusedWithAReason) {
  ::unsetenv("NOTIFY_SOCKET");
  {
    const util::Result<std::optional<NotifySocket>> unset = NotifySocket::from_environment();
    ASSERT_TRUE(unset.ok()) << "not under systemd: nothing to say, got: " << unset.error();
    EXPECT_FALSE(unset.value());
  }
  ::setenv("NOTIFY_SOCKET", "relative/path", 1);
  {
    const util::Result<std::optional<NotifySocket>> bad = NotifySocket::from_environment();
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().find("NOTIFY_SOCKET=relative/path: not an absolute path"),
              std::string::npos)
        << bad.error();
  }
  ::unsetenv("NOTIFY_SOCKET");

  using Interval = util::Result<std::optional<std::chrono::microseconds>>;
  ::unsetenv("WATCHDOG_PID");
  ::setenv("WATCHDOG_USEC", "5000000", 1);
  const Interval five = watchdog_interval_from_environment();
  ASSERT_TRUE(five.ok()) << five.error();
  EXPECT_EQ(five.value(), std::chrono::microseconds(5'000'000));
  ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);
  const Interval other = watchdog_interval_from_environment();
  ASSERT_TRUE(other.ok()) << other.error();
  EXPECT_FALSE(other.value()) << "meant for another process";
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  const Interval ours = watchdog_interval_from_environment();
  ASSERT_TRUE(ours.ok()) << ours.error();
  EXPECT_TRUE(ours.value());
  for (const char* bad : {"abc", "-5", "0", "12x"}) {
    ::setenv("WATCHDOG_USEC", bad, 1);
    const Interval refused = watchdog_interval_from_environment();
    ASSERT_FALSE(refused.ok()) << bad;
    EXPECT_NE(refused.error().find(std::string("WATCHDOG_USEC=") + bad), std::string::npos)
        << refused.error();
  }
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
}

}  // namespace
}  // namespace contourd::daemon
