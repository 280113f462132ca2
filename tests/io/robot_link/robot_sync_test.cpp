// The `robot` sync source: a status frame arriving on a real AsioRobotLink (against the scripted
// fake robot) is the sync; none by the deadline is a timeout.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <thread>

#include "contourd/io/asio_robot_link.hpp"
#include "contourd/io/robot_sync.hpp"
#include "fake_robot_server.hpp"
#include "link_rig.hpp"

namespace contourd::io {
namespace {

using fakes::FakeRobotServer;
using test::drive_until;
using test::loopback_config;
using test::ms;
using util::monotonic_now_ns;
using util::Nanos;
using namespace std::chrono_literals;

protocol::StatusFrame status(std::uint32_t seq) {
  protocol::StatusFrame s;
  s.seq = seq;
  s.flags = protocol::status_moving;
  return s;
}

TEST(RobotSync, AStatusFrameIsTheSync) {
  FakeRobotServer robot;
  const std::unique_ptr<AsioRobotLink> owned_link = test::open_link(loopback_config(robot.port()));
  ASSERT_TRUE(owned_link);
  AsioRobotLink& link = *owned_link;
  RobotSync sync(link);
  EXPECT_STREQ(sync.name(), "robot");
  ASSERT_TRUE(test::connect_to(link, robot)) << link.last_error();

  const Nanos before = monotonic_now_ns();
  ASSERT_TRUE(robot.send_status(status(0)));
  const SyncEvent event = sync.wait(monotonic_now_ns() + 2000 * ms);
  const Nanos after = monotonic_now_ns();
  EXPECT_EQ(event.status, SyncStatus::ok);
  EXPECT_EQ(event.events, 1u);
  EXPECT_EQ(event.t_ns, link.latest_status().t_ns);
  EXPECT_GE(event.t_ns, before);
  EXPECT_LE(event.t_ns, after);
  EXPECT_STREQ(event.error, "");
}

TEST(RobotSync, TheSyncTimeIsWhenTheFrameArrivedNotWhenItWasRead) {
  FakeRobotServer robot;
  const std::unique_ptr<AsioRobotLink> owned_link = test::open_link(loopback_config(robot.port()));
  ASSERT_TRUE(owned_link);
  AsioRobotLink& link = *owned_link;
  RobotSync sync(link);
  ASSERT_TRUE(test::connect_to(link, robot)) << link.last_error();

  const Nanos sent_before = monotonic_now_ns();
  ASSERT_TRUE(robot.send_status(status(0)));  // returns once the server's write() has returned
  const Nanos sent_after = monotonic_now_ns();
  std::this_thread::sleep_for(30ms);  // the frame waits in the socket, as behind a late wake-up
  const Nanos wait_started = monotonic_now_ns();
  const SyncEvent event = sync.wait(monotonic_now_ns() + 2000 * ms);
  ASSERT_EQ(event.status, SyncStatus::ok);
  EXPECT_EQ(link.stats().kernel_stamped_frames, 1u);
  EXPECT_GE(event.t_ns, sent_before);
  // Loopback stamps the frame inside the sender's write() unless the kernel is told to stamp
  // at the receive queue instead (net.core.netdev_tstamp_prequeue = 0): then before the wait.
  std::ifstream prequeue("/proc/sys/net/core/netdev_tstamp_prequeue");
  int stamped_on_send = 1;
  prequeue >> stamped_on_send;
  EXPECT_LE(event.t_ns, stamped_on_send != 0 ? sent_after : wait_started);
  EXPECT_LT(event.t_ns, wait_started);
}

TEST(RobotSync, NoStatusFrameByTheDeadlineIsATimeout) {
  FakeRobotServer robot;
  const std::unique_ptr<AsioRobotLink> owned_link = test::open_link(loopback_config(robot.port()));
  ASSERT_TRUE(owned_link);
  AsioRobotLink& link = *owned_link;
  RobotSync sync(link);
  ASSERT_TRUE(test::connect_to(link, robot)) << link.last_error();
  const SyncEvent event = sync.wait(monotonic_now_ns() + 30 * ms);
  EXPECT_EQ(event.status, SyncStatus::timeout);
  EXPECT_EQ(event.events, 0u);
  EXPECT_EQ(event.t_ns, 0);
  EXPECT_EQ(link.state(), LinkState::connected);  // a quiet robot is not a broken link
}

TEST(RobotSync, TimesOutWhileTheRobotRefuses) {
  FakeRobotServer robot;
  robot.refuse();
  const std::unique_ptr<AsioRobotLink> owned_link = test::open_link(loopback_config(robot.port()));
  ASSERT_TRUE(owned_link);
  AsioRobotLink& link = *owned_link;
  RobotSync sync(link);
  const SyncEvent event = sync.wait(monotonic_now_ns() + 50 * ms);
  EXPECT_EQ(event.status, SyncStatus::timeout);
  EXPECT_EQ(link.state(), LinkState::disconnected);
  EXPECT_GE(link.connect_attempts(), 1u);
}

TEST(RobotSync, FramesQueuedSinceTheLastSyncCountAsABurst) {
  FakeRobotServer robot;
  const std::unique_ptr<AsioRobotLink> owned_link = test::open_link(loopback_config(robot.port()));
  ASSERT_TRUE(owned_link);
  AsioRobotLink& link = *owned_link;
  RobotSync sync(link);
  ASSERT_TRUE(test::connect_to(link, robot)) << link.last_error();
  ASSERT_TRUE(robot.send_status(status(0)));
  ASSERT_EQ(sync.wait(monotonic_now_ns() + 2000 * ms).events, 1u);

  // The cycle overran: two syncs came in while it was busy (drained by its poll()).
  ASSERT_TRUE(robot.send_status(status(0)));
  ASSERT_TRUE(robot.send_status(status(0)));
  const Nanos guard = monotonic_now_ns() + 2000 * ms;
  while (link.stats().status_frames < 3 && monotonic_now_ns() < guard) {
    link.poll(monotonic_now_ns());
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_EQ(link.stats().status_frames, 3u);
  const SyncEvent event = sync.wait(monotonic_now_ns());
  EXPECT_EQ(event.status, SyncStatus::ok);
  EXPECT_EQ(event.events, 2u);
  EXPECT_EQ(sync.wait(monotonic_now_ns() + 20 * ms).status, SyncStatus::timeout);
}

TEST(RobotSync, FollowsAPeriodicRobot) {
  FakeRobotServer robot;
  robot.send_every(20ms);
  const std::unique_ptr<AsioRobotLink> owned_link = test::open_link(loopback_config(robot.port()));
  ASSERT_TRUE(owned_link);
  AsioRobotLink& link = *owned_link;
  RobotSync sync(link);
  ASSERT_TRUE(test::connect_to(link, robot)) << link.last_error();
  ASSERT_EQ(link.send(protocol::CommandFrame{}), SendStatus::sent);
  ASSERT_TRUE(robot.wait_for_commands(1, 2000ms));
  Nanos previous = 0;
  for (int i = 0; i < 5; ++i) {
    const SyncEvent event = sync.wait(monotonic_now_ns() + 2000 * ms);
    ASSERT_EQ(event.status, SyncStatus::ok) << link.last_error();
    EXPECT_GE(event.events, 1u);
    EXPECT_GT(event.t_ns, previous);
    previous = event.t_ns;
  }
  // Every frame after the first wait was sent after the robot had command 1: it reports seq 1.
  EXPECT_EQ(link.latest_status().frame.seq, 1u);
  EXPECT_GE(robot.statuses_sent(), 5u);
}

}  // namespace
}  // namespace contourd::io
