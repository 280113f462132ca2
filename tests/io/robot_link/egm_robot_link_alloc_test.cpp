// The EGM link runs in the real-time cycle: after open(), poll(), wait_status(), send() and the
// robot sync must not touch the heap, in a session, on strangers' datagrams and garbage, on
// seqno gaps, on silence and on a new session. Its own executable (allocation_counter.hpp
// replaces malloc and friends). Only the calling thread is counted, and not while it calls the
// fake robot, which allocates freely and is not under test.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include <chrono>
#include <memory>
#include <string>

#include "contourd/io/egm_robot_link.hpp"
#include "contourd/io/robot_sync.hpp"
#include "contourd/runtime/egm_target.hpp"
#include "fake_egm_robot.hpp"
#include "link_rig.hpp"

using contourd::fakes::heap::allocations;
using contourd::fakes::heap::counting;

namespace contourd::io {
namespace {

using namespace std::chrono_literals;
using test::ms;
using util::monotonic_now_ns;

template <class F>
void uncounted(F control) {
  counting = false;
  control();
  counting = true;
}

TEST(EgmRobotLinkAlloc, CountingWorks) {
  counting = true;
  allocations = 0;
  ::operator delete(::operator new(16));
  counting = false;
  EXPECT_EQ(allocations, 1u);
}

TEST(EgmRobotLinkAlloc, NoHeapCallInAThousandCyclesNorOnTheFaultPaths) {
  runtime::EgmTarget model;
  EgmLinkOptions o;
  o.host = "127.0.0.1";
  o.port = 0;
  o.timeout_s = 0.5;  // long enough that a busy machine does not end the session
  util::Result<std::unique_ptr<EgmRobotLink>> opened = EgmRobotLink::open(o, model);
  ASSERT_TRUE(opened.ok()) << opened.error();
  const std::unique_ptr<EgmRobotLink> owned = opened.take();
  EgmRobotLink& link = *owned;
  RobotSync sync(link);
  fakes::FakeEgmRobot robot;
  fakes::FakeEgmRobot stranger("127.0.0.2");
  robot.set_target_port(link.local_port());
  stranger.set_target_port(link.local_port());
  robot.follow(true);
  robot.stream_every(2ms);
  protocol::CommandFrame command;
  command.ddx_mm = 0.2f;
  command.dz_mm = 1.5f;
  command.dtheta_x_deg = 0.01f;
  command.flags = protocol::flag_motion;
  ASSERT_EQ(sync.wait(monotonic_now_ns() + 2000 * ms).status, SyncStatus::ok);  // warm-up
  ASSERT_EQ(link.send(command), SendStatus::sent);

  int not_sent = 0, no_sync = 0;
  counting = true;
  allocations = 0;
  for (int cycle = 0; cycle < 1000; ++cycle) {
    if (cycle % 100 == 50) {
      uncounted([&] {
        stranger.send_now();
        robot.send_raw(std::string("\x0A\x05\x08", 3));
        robot.set_next_seqno(static_cast<std::uint32_t>(100000 + cycle * 20));  // a gap
      });
    }
    if (sync.wait(monotonic_now_ns() + 2000 * ms).status != SyncStatus::ok) ++no_sync;
    link.poll(monotonic_now_ns());
    if (link.send(command) != SendStatus::sent) ++not_sent;
  }
  // Silence ends the session; the next two messages start another (the first proposes it).
  uncounted([&] { robot.stop_streaming(); });
  const bool ended = test::drive_until(link, [&] { return link.state() != LinkState::connected; });
  uncounted([&] {
    robot.send_now();
    robot.send_now();
  });
  const bool again = test::drive_until(link, [&] { return link.stats().connects == 2; });
  const bool sent_again = link.send(command) == SendStatus::sent;
  counting = false;

  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(no_sync, 0);
  EXPECT_EQ(not_sent, 0);
  EXPECT_TRUE(ended);
  EXPECT_TRUE(again);
  EXPECT_TRUE(sent_again);
  EXPECT_GE(link.stats().foreign_datagrams, 10u);
  EXPECT_GE(link.stats().bad_datagrams, 10u);
  EXPECT_GE(link.stats().seq_gaps, 10u);
}

}  // namespace
}  // namespace contourd::io
