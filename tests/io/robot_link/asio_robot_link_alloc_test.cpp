// The robot link runs in the real-time cycle: after construction, send(), poll(), wait_status()
// and the robot sync must not touch the heap, neither connected nor while connecting, failing,
// reconnecting or closing on a fault. This binary replaces the global operator new/delete with
// counting versions (hence its own executable). Only the calling thread is counted, and not
// while it calls the fake robot's controls: the fake allocates freely and is not under test.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include <chrono>
#include <cstdlib>
#include <new>
#include <string>

#include "contourd/io/asio_robot_link.hpp"
#include "contourd/io/robot_sync.hpp"
#include "fake_robot_server.hpp"
#include "link_rig.hpp"

using contourd::fakes::heap::allocations;
using contourd::fakes::heap::counting;

namespace contourd::io {
namespace {

using test::ms;
using util::monotonic_now_ns;
using util::Nanos;
using namespace std::chrono_literals;

TEST(AsioRobotLinkAlloc, CountingWorks) {
  // A direct call: the compiler may drop a new-expression whose result is unused.
  counting = true;
  allocations = 0;
  ::operator delete(::operator new(16));
  counting = false;
  EXPECT_EQ(allocations, 1u);
}

TEST(AsioRobotLinkAlloc, NoAllocationInThousandSendWaitCycles) {
  fakes::FakeRobotServer robot;
  robot.echo_commands();  // like the RAPID program: a status frame per command
  const std::unique_ptr<AsioRobotLink> owned_link =
      test::open_link(test::loopback_config(robot.port()));
  ASSERT_TRUE(owned_link);
  AsioRobotLink& link = *owned_link;
  RobotSync sync(link);
  ASSERT_TRUE(test::connect_to(link, robot)) << link.last_error();
  protocol::CommandFrame command;
  command.ddx_mm = 0.5f;
  command.move_time_s = 0.004f;
  command.flags = protocol::flag_motion;
  ASSERT_EQ(link.send(command), SendStatus::sent);  // warm-up cycle, outside the count
  ASSERT_EQ(sync.wait(monotonic_now_ns() + 2000 * ms).status, SyncStatus::ok);

  int not_sent = 0;
  int no_sync = 0;
  counting = true;
  allocations = 0;
  for (int cycle = 0; cycle < 1000; ++cycle) {
    link.poll(monotonic_now_ns());
    if (link.send(command) != SendStatus::sent) ++not_sent;
    if (sync.wait(monotonic_now_ns() + 2000 * ms).status != SyncStatus::ok) ++no_sync;
  }
  counting = false;

  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(not_sent, 0);
  EXPECT_EQ(no_sync, 0);
  EXPECT_EQ(link.stats().last_sent_seq, 1001u);
  EXPECT_EQ(link.stats().last_status_seq, 1001u);
  EXPECT_EQ(link.stats().commands_behind, 0u);
  EXPECT_EQ(link.stats().status_frames, 1001u);
  EXPECT_EQ(link.stats().connects, 1u);
  EXPECT_EQ(robot.command_count(), 1001u);
}

// Runs a fake-robot control without counting its allocations.
template <class F>
void uncounted(F control) {
  counting = false;
  control();
  counting = true;
}

TEST(AsioRobotLinkAlloc, NoAllocationOnConnectFaultAndReconnectPaths) {
  fakes::FakeRobotServer robot;
  robot.refuse();
  robot.echo_commands();
  const std::unique_ptr<AsioRobotLink> owned_link =
      test::open_link(test::loopback_config(robot.port()));
  ASSERT_TRUE(owned_link);
  AsioRobotLink& link = *owned_link;
  protocol::CommandFrame command;
  command.flags = protocol::flag_motion;
  // Connected, and the fake has accepted this connection (its wait is not counted).
  const auto connect = [&] {
    if (!test::drive_until(link, [&] { return link.state() == LinkState::connected; })) {
      return false;
    }
    bool accepted = false;
    uncounted([&] { accepted = robot.wait_for_connections(link.stats().connects, 3000ms); });
    return accepted;
  };
  const auto disconnected = [&] { return link.state() == LinkState::disconnected; };

  counting = true;
  allocations = 0;
  // Refused twice (connect, fail, back off, again).
  const bool refused_twice = test::drive_until(link, [&] { return link.connect_attempts() >= 2; });
  const bool refused_down = test::drive_until(link, disconnected);
  uncounted([&] { robot.restart(); });
  const bool up = connect();
  const bool sent = link.send(command) == SendStatus::sent;
  const bool echoed = link.wait_status(monotonic_now_ns() + 2000 * ms);
  // A wrong-magic frame closes the link; it reconnects.
  protocol::Frame bad = protocol::encode(protocol::StatusFrame{});
  bad[0] = std::byte{0};
  uncounted([&] { robot.send_raw(bad); });
  const bool closed_on_bad_frame =
      test::drive_until(link, [&] { return link.stats().protocol_errors == 1; });
  const bool up_again = connect();
  // The robot drops the connection; it reconnects.
  uncounted([&] { robot.close_client(); });
  const bool dropped = test::drive_until(link, disconnected);
  const bool up_third = connect();
  // The robot stalls; the link gives up on it.
  uncounted([&] { robot.stop_reading(); });
  SendStatus last = SendStatus::sent;
  const Nanos guard = monotonic_now_ns() + 5000 * ms;
  while (last != SendStatus::error && monotonic_now_ns() < guard) last = link.send(command);
  counting = false;

  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(refused_twice);
  EXPECT_TRUE(refused_down);
  EXPECT_TRUE(up);
  EXPECT_TRUE(sent);
  EXPECT_TRUE(echoed);
  EXPECT_TRUE(closed_on_bad_frame);
  EXPECT_TRUE(up_again);
  EXPECT_TRUE(dropped);
  EXPECT_TRUE(up_third);
  EXPECT_EQ(last, SendStatus::error);
  EXPECT_EQ(link.stats().connects, 3u);
  EXPECT_EQ(link.stats().protocol_errors, 1u);
  EXPECT_NE(std::string(link.last_error()).find("peer stalled"), std::string::npos)
      << link.last_error();
}

}  // namespace
}  // namespace contourd::io
