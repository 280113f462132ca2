// The real contourd under a stand-in for systemd: READY, STATUS, WATCHDOG and STOPPING on a fake
// NOTIFY_SOCKET (a real datagram socket), the watchdog left unfed while the cycle really hangs
// (a sensor read blocked on a FIFO, as on a wedged driver), and the single-instance lock.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "daemon_env.hpp"
#include "fake_notify_socket.hpp"

namespace contourd::testing {
namespace {

using namespace std::chrono_literals;
using fakes::DaemonProcess;
using fakes::FakeNotifySocket;

class DaemonServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fakes::make_temp_dir("contourd-service");
    config_path_ = dir_ + "/contourd.yaml";
    robot_.send_manually();
  }

  void write_config(std::map<std::string, std::string> overrides = {}) {
    fakes::write_file(config_path_, daemon_yaml(tool_.tree.root(), robot_.port(),
                                                dir_ + "/telemetry.csv", std::move(overrides)));
  }

  /// The daemon with `env` set for it only ("NAME" -> value).
  std::unique_ptr<DaemonProcess> start(const std::string& work_dir,
                                       const std::map<std::string, std::string>& env = {}) {
    for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
    auto p = std::make_unique<DaemonProcess>(
        fakes::contourd_binary(), std::vector<std::string>{"--config", config_path_}, work_dir);
    for (const auto& [k, v] : env) ::unsetenv(k.c_str());
    return p;
  }

  fakes::FakeRobotServer robot_;
  ToolFake tool_;
  std::string dir_, config_path_;
};

TEST_F(DaemonServiceTest, ReadyAfterTheFirstSyncAndNoWatchdogWhileTheCycleHangs) {
  write_config();
  FakeNotifySocket systemd(dir_ + "/notify");
  auto daemon = start(dir_, {{"NOTIFY_SOCKET", systemd.address()}, {"WATCHDOG_USEC", "600000"}});
  ASSERT_TRUE(robot_.wait_for_connections(1, 10s)) << daemon->stderr_text();
  // Connected, devices open, no sync yet: the daemon says what it waits for, and is not ready.
  ASSERT_TRUE(systemd.wait_for("STATUS=waiting for the first sync from", 10s))
      << daemon->stderr_text();
  const auto first_sync = FakeNotifySocket::Clock::now();
  EXPECT_TRUE(systemd.with("READY=1").empty());

  robot_.send_every(50ms);
  ASSERT_TRUE(systemd.wait_for("READY=1", 10s)) << daemon->stderr_text();
  ASSERT_EQ(systemd.with("READY=1").size(), 1u);
  EXPECT_GE(systemd.with("READY=1").front().at, first_sync);
  const auto ready_at = systemd.with("READY=1").front().at;
  ASSERT_TRUE(systemd.wait_for("WATCHDOG=1", 10s, ready_at));

  // Hang the cycle for real: the dz potentiometer's file becomes a FIFO nobody writes, so the
  // cycle's next read blocks in open(2).
  const std::string raw = tool_.tree.root() + "/" + fakes::SysfsTree::raw_file(0, 0);
  const std::string fifo = dir_ + "/dz.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  ASSERT_EQ(::link(fifo.c_str(), (raw + ".fifo").c_str()), 0);
  ASSERT_EQ(::rename((raw + ".fifo").c_str(), raw.c_str()), 0);
  const auto hung_at = FakeNotifySocket::Clock::now();

  ASSERT_TRUE(systemd.wait_for("STATUS=cycle hung: no progress for", 20s)) << daemon->stderr_text();
  const auto hung = [&] { return systemd.with("STATUS=cycle hung: no progress for"); };
  for (int i = 0; i < 1000 && hung().size() < 4; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_GE(hung().size(), 4u);
  EXPECT_TRUE(systemd.with("WATCHDOG=1", hung().front().at).empty())
      << "the watchdog was fed while the cycle hung";
  EXPECT_TRUE(daemon->running());

  // Free it: a regular file again, and the blocked open given its writer.
  const auto released = FakeNotifySocket::Clock::now();
  tool_.set(0, 0, 0);
  {
    const int w = ::open(fifo.c_str(), O_WRONLY | O_CLOEXEC);
    ASSERT_GE(w, 0);
    ASSERT_EQ(::write(w, "1500\n", 5), 5);
    ::close(w);
  }
  ASSERT_TRUE(systemd.wait_for("WATCHDOG=1", 10s, released)) << daemon->stderr_text();
  // Measured, for the record (not asserted: wake-up times on this kernel are not bounded).
  const auto ms = [](auto d) {
    return static_cast<long long>(std::chrono::duration_cast<std::chrono::milliseconds>(d).count());
  };
  auto last_fed = ready_at;
  for (const auto& m : systemd.with("WATCHDOG=1", ready_at)) {
    if (m.at < released) last_fed = m.at;
  }
  const auto fed_again = systemd.with("WATCHDOG=1", released).front().at;
  std::printf(
      "hang to the first 'cycle hung' status: %lld ms; the cycle held for %lld ms; the watchdog "
      "went unfed for %lld ms (last WATCHDOG %lld ms after the hang began, next %lld ms after "
      "the release)\n",
      ms(hung().front().at - hung_at), ms(released - hung_at), ms(fed_again - last_fed),
      ms(last_fed - hung_at), ms(fed_again - released));

  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(10s), 0) << daemon->stderr_text();
  ASSERT_TRUE(systemd.wait_for("STOPPING=1", 5s));
  EXPECT_TRUE(systemd.messages().back().has("STOPPING=1"));
  const std::string log = daemon->stderr_text();
  EXPECT_NE(log.find("cycle hung: no progress for"), std::string::npos) << log;
  EXPECT_NE(log.find("cycle going again after"), std::string::npos) << log;
  EXPECT_NE(log.find("systemd: notifying " + systemd.address()), std::string::npos) << log;
}

TEST_F(DaemonServiceTest, ASecondDaemonRefusesAndNamesTheOneRunning) {
  const std::string lock = dir_ + "/run/contourd.lock";  // its directory does not exist yet
  write_config({{"service.lock_file", lock}});
  auto first = start(dir_);
  ASSERT_TRUE(robot_.wait_for_connections(1, 10s)) << first->stderr_text();

  const std::string second_dir = dir_ + "/second";
  ASSERT_EQ(::mkdir(second_dir.c_str(), 0755), 0);
  auto second = start(second_dir);
  ASSERT_EQ(second->wait(10s), 1) << second->stderr_text();
  const std::string err = second->stderr_text();
  EXPECT_NE(err.find("another contourd is running on this cell (pid " +
                     std::to_string(first->pid()) + ", config " + config_path_),
            std::string::npos)
      << err;
  EXPECT_NE(err.find(lock + " (service.lock_file)"), std::string::npos) << err;
  EXPECT_EQ(robot_.connections(), 1u) << "the second daemon touched no device";
  EXPECT_TRUE(first->running());

  // The lock lives as long as the process: once the first is gone, a new one starts.
  first->signal(SIGTERM);
  ASSERT_EQ(first->wait(10s), 0) << first->stderr_text();
  auto third = start(second_dir);
  ASSERT_TRUE(robot_.wait_for_connections(2, 10s)) << third->stderr_text();
  third->signal(SIGTERM);
  ASSERT_EQ(third->wait(10s), 0) << third->stderr_text();
}

TEST_F(DaemonServiceTest, ALockFileThatCannotBeMadeStopsTheStartWithItsPath) {
  const std::string blocker = dir_ + "/not-a-dir";
  fakes::write_file(blocker, "x");
  write_config({{"service.lock_file", blocker + "/contourd.lock"}});
  auto daemon = start(dir_);
  ASSERT_EQ(daemon->wait(10s), 1) << daemon->stderr_text();
  EXPECT_NE(daemon->stderr_text().find("service.lock_file " + blocker + "/contourd.lock: cannot"),
            std::string::npos)
      << daemon->stderr_text();
  EXPECT_EQ(robot_.connections(), 0u);
}

}  // namespace
}  // namespace contourd::testing
