// EgmRobotLink against FakeEgmRobot (real UDP sockets on loopback; the fake speaks libprotobuf):
// sessions, the planned pose each command makes, the status it presents, the robot's conditions,
// seqno gaps, datagrams from strangers and garbage, silence, and where the answer goes.
#include "contourd/io/egm_robot_link.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "contourd/io/robot_sync.hpp"
#include "contourd/runtime/egm_target.hpp"
#include "fake_egm_robot.hpp"
#include "link_rig.hpp"

namespace contourd::io {
namespace {

using namespace std::chrono_literals;
using test::drive_until;
using test::ms;

EgmLinkOptions loopback_options() {
  EgmLinkOptions o;
  o.host = "127.0.0.1";
  o.port = 0;         // the kernel picks one
  o.timeout_s = 5.0;  // a busy machine never ends a session by accident
  o.max_seqno_gap = 3;
  o.max_tracking_error_mm = 20;
  return o;
}

struct Rig {
  runtime::EgmTarget model;
  std::unique_ptr<EgmRobotLink> link;
  fakes::FakeEgmRobot robot;

  explicit Rig(EgmLinkOptions o = loopback_options()) {
    util::Result<std::unique_ptr<EgmRobotLink>> opened = EgmRobotLink::open(o, model);
    EXPECT_TRUE(opened.ok()) << opened.error();
    if (opened.ok()) link = opened.take();
    robot.set_target_port(link->local_port());
  }

  std::uint64_t taken() const {
    const LinkStats& s = link->stats();
    return s.status_frames + s.bad_datagrams + s.foreign_datagrams + s.seq_echoes +
           s.unconfirmed_starts + s.refused_starts;
  }

  /// Sends one message and drives the link until it has taken it (or something else changed);
  /// when that message was the first of a would-be session, a second one to confirm it.
  bool deliver() {
    const std::uint64_t candidates = link->stats().unconfirmed_starts;
    std::uint64_t before = taken();
    robot.send_now();
    if (!drive_until(*link, [&] { return taken() > before; })) return false;
    if (link->stats().unconfirmed_starts == candidates) return true;
    before = taken();
    robot.send_now();
    return drive_until(*link, [&] { return taken() > before; });
  }

  protocol::CommandFrame motion(float ddx, float ddy, float ddz) const {
    protocol::CommandFrame f;
    f.ddx_mm = ddx;
    f.ddy_mm = ddy;
    f.ddz_mm = ddz;
    f.move_time_s = 0.004f;
    f.flags = protocol::flag_motion;
    return f;
  }

  abb::egm::EgmPose last_planned() {
    EXPECT_TRUE(robot.wait_for_replies(1, 2000ms));
    const auto replies = robot.replies();
    EXPECT_FALSE(replies.empty());
    return replies.empty() ? abb::egm::EgmPose{} : replies.back().message.planned().cartesian();
  }
};

TEST(EgmRobotLink, TheFirstMessageStartsASessionAndIsTheStatus) {
  Rig r;
  EXPECT_EQ(r.link->state(), LinkState::disconnected);
  EXPECT_EQ(r.link->send(r.motion(1, 0, 0)), SendStatus::not_connected);
  r.robot.edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_feedback()->mutable_cartesian()->mutable_pos()->set_x(812.5);
    m.mutable_header()->set_tm(0);
  });
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->state(), LinkState::connected);
  EXPECT_EQ(r.link->stats().connects, 1u);
  const StatusEvent& s = r.link->latest_status();
  EXPECT_FLOAT_EQ(s.frame.x_mm, 812.5f);
  EXPECT_FLOAT_EQ(s.frame.z_mm, 1000.0f);
  // Pointing down, 180 degrees about y: Euler ZYX (180, 0, 180).
  EXPECT_NEAR(std::abs(s.frame.ez_deg), 180.0, 1e-4);
  EXPECT_NEAR(s.frame.ey_deg, 0.0, 1e-4);
  EXPECT_NEAR(std::abs(s.frame.ex_deg), 180.0, 1e-4);
  EXPECT_EQ(s.frame.flags, protocol::status_moving);  // EGM running
  EXPECT_GT(s.t_ns, 0);
  EXPECT_EQ(r.link->condition(), RobotCondition::ok);
}

TEST(EgmRobotLink, EachCommandMovesThePlannedPoseInTheToolFrame) {
  Rig r;
  ASSERT_TRUE(r.deliver());
  // The tool points down (tool x = base -x, tool z = base -z): a step of (1, 2, 3) in the tool
  // frame is (-1, 2, -3) in the base frame, from the robot's planned (800, 0, 1000).
  ASSERT_EQ(r.link->send(r.motion(1, 2, 3)), SendStatus::sent);
  ASSERT_TRUE(r.robot.wait_for_replies(1, 2000ms));
  abb::egm::EgmSensor first = r.robot.replies()[0].message;
  EXPECT_EQ(first.header().seqno(), 1u);
  EXPECT_EQ(first.header().mtype(), abb::egm::EgmHeader::MSGTYPE_CORRECTION);
  EXPECT_NEAR(first.planned().cartesian().pos().x(), 799.0, 1e-5);
  EXPECT_NEAR(first.planned().cartesian().pos().y(), 2.0, 1e-5);
  EXPECT_NEAR(first.planned().cartesian().pos().z(), 997.0, 1e-5);
  EXPECT_NEAR(std::abs(first.planned().cartesian().orient().u2()), 1.0, 1e-9);
  // The next step starts from the last planned pose, not from the robot's feedback.
  ASSERT_EQ(r.link->send(r.motion(1, 0, 0)), SendStatus::sent);
  ASSERT_TRUE(r.robot.wait_for_replies(2, 2000ms));
  const auto second = r.robot.replies()[1].message;
  EXPECT_EQ(second.header().seqno(), 2u);
  EXPECT_NEAR(second.planned().cartesian().pos().x(), 798.0, 1e-5);
  // A frame without MOTION repeats the planned pose.
  protocol::CommandFrame hold;
  hold.dz_mm = 3;
  ASSERT_EQ(r.link->send(hold), SendStatus::sent);
  ASSERT_TRUE(r.robot.wait_for_replies(3, 2000ms));
  EXPECT_NEAR(r.robot.replies()[2].message.planned().cartesian().pos().x(), 798.0, 1e-5);
  EXPECT_EQ(r.link->stats().last_sent_seq, 3u);
}

TEST(EgmRobotLink, ATurnPivotsAboutThePlateNotTheFixedTcp) {
  Rig r;
  ASSERT_TRUE(r.deliver());
  protocol::CommandFrame turn;
  turn.dz_mm = 10;
  turn.dtheta_x_deg = 90;
  turn.flags = protocol::flag_motion;
  ASSERT_EQ(r.link->send(turn), SendStatus::sent);
  const abb::egm::EgmPose p = r.last_planned();
  // Tool frame: the fixed TCP moves to (0, 10, 10) (tool_pose_test); pointing down that is
  // (0, 10, -10) in the base frame.
  EXPECT_NEAR(p.pos().x(), 800.0, 1e-5);
  EXPECT_NEAR(p.pos().y(), 10.0, 1e-5);
  EXPECT_NEAR(p.pos().z(), 990.0, 1e-5);
}

TEST(EgmRobotLink, AStopHoldsTheRobotWhereItsFeedbackSaysItIs) {
  Rig r;
  r.robot.edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_feedback()->mutable_cartesian()->mutable_pos()->set_x(795);
  });
  ASSERT_TRUE(r.deliver());
  ASSERT_EQ(r.link->send(r.motion(4, 0, 0)), SendStatus::sent);
  protocol::CommandFrame stop;
  stop.flags = protocol::flag_stop;
  ASSERT_EQ(r.link->send(stop), SendStatus::sent);
  ASSERT_TRUE(r.robot.wait_for_replies(2, 2000ms));
  EXPECT_NEAR(r.robot.replies()[1].message.planned().cartesian().pos().x(), 795.0, 1e-9);
}

TEST(EgmRobotLink, TheSessionAnswersOnlyThePortItStartedWith) {
  Rig r;
  ASSERT_TRUE(r.deliver());
  fakes::FakeEgmRobot second;  // the same address (127.0.0.1), another port
  second.set_target_port(r.link->local_port());
  second.set_next_seqno(2);
  second.send_now();
  ASSERT_TRUE(drive_until(*r.link, [&] { return r.link->stats().foreign_datagrams == 1; }));
  EXPECT_EQ(r.link->stats().status_frames, 1u) << "no sync from another port";
  EXPECT_NE(std::string(r.link->last_error()).find("the session's robot is"), std::string::npos)
      << r.link->last_error();
  ASSERT_EQ(r.link->send(r.motion(1, 0, 0)), SendStatus::sent);
  ASSERT_TRUE(r.robot.wait_for_replies(1, 2000ms));
  EXPECT_EQ(second.reply_count(), 0u) << "never answered";
}

TEST(EgmRobotLink, ARepeatedOrOlderSeqnoIsNoSync) {
  Rig r;
  r.robot.set_next_seqno(10);
  ASSERT_TRUE(r.deliver());  // 10 proposes the session, 11 confirms it: the newest is 11
  ASSERT_EQ(r.link->stats().status_frames, 1u);
  r.robot.set_next_seqno(11);  // the same message again
  ASSERT_TRUE(r.deliver());
  r.robot.set_next_seqno(7);  // an older one
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->stats().status_frames, 1u);
  EXPECT_EQ(r.link->stats().seq_echoes, 2u);
  EXPECT_NE(std::string(r.link->last_error()).find("seqno 7 ignored"), std::string::npos)
      << r.link->last_error();
  r.robot.set_next_seqno(12);
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->stats().status_frames, 2u) << "the next new one is";
}

TEST(EgmRobotLink, OneDatagramStartsNoSession) {
  Rig r;
  // A single EgmRobot (injected before the robot's stream, or the robot's own first): nothing.
  r.robot.send_now();
  ASSERT_TRUE(drive_until(*r.link, [&] { return r.link->stats().unconfirmed_starts == 1; }));
  EXPECT_EQ(r.link->state(), LinkState::disconnected);
  EXPECT_EQ(r.link->send(r.motion(1, 0, 0)), SendStatus::not_connected);
  // The next from another port, or one standing elsewhere, proposes again instead.
  fakes::FakeEgmRobot other;
  other.set_target_port(r.link->local_port());
  other.set_next_seqno(2);
  other.send_now();
  ASSERT_TRUE(drive_until(*r.link, [&] { return r.link->stats().unconfirmed_starts == 2; }));
  r.robot.edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_feedback()->mutable_cartesian()->mutable_pos()->set_x(1100.0);
    m.mutable_planned()->mutable_cartesian()->mutable_pos()->set_x(1100.0);
  });
  r.robot.send_now();  // 300 mm from where the other one stood
  ASSERT_TRUE(drive_until(*r.link, [&] { return r.link->stats().unconfirmed_starts == 3; }));
  EXPECT_EQ(r.link->state(), LinkState::disconnected);
  // Two in a row from the same robot, standing still: the session starts, at its own pose.
  r.robot.send_now();
  ASSERT_TRUE(drive_until(*r.link, [&] { return r.link->state() == LinkState::connected; }));
  EXPECT_EQ(r.link->stats().connects, 1u);
  EXPECT_EQ(other.reply_count(), 0u);
}

TEST(EgmRobotLink, ASessionStartsOnlyWhereTheRobotStands) {
  Rig r;  // max_tracking_error_mm 20
  // A message whose planned pose is 300 mm from its measured one (an injected target): refused.
  r.robot.edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_planned()->mutable_cartesian()->mutable_pos()->set_x(1100.0);
  });
  ASSERT_TRUE(drive_until(*r.link, [&] {
    r.robot.send_now();
    return r.link->stats().refused_starts > 0;
  }));
  EXPECT_EQ(r.link->state(), LinkState::disconnected);
  EXPECT_NE(std::string(r.link->last_error()).find("300.0 mm from the measured one"),
            std::string::npos)
      << r.link->last_error();
  EXPECT_EQ(r.link->send(r.motion(1, 0, 0)), SendStatus::not_connected) << "nothing streamed";
  // Planned and measured agree a little apart: the session starts at the measured pose.
  r.robot.edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_planned()->mutable_cartesian()->mutable_pos()->set_x(810.0);
  });
  ASSERT_TRUE(r.deliver());
  ASSERT_EQ(r.link->state(), LinkState::connected);
  ASSERT_EQ(r.link->send(r.motion(0, 0, 0)), SendStatus::sent);
  EXPECT_NEAR(r.last_planned().pos().x(), 800.0, 1e-9) << "from feedBack, not planned";
}

TEST(EgmRobotLink, ALostTrackHoldsTheRobotWhereItStandsInAnyState) {
  Rig r;  // max_tracking_error_mm 20
  ASSERT_TRUE(r.deliver());
  // The reference runs 30 mm ahead of a robot that does not follow: tracking_lost, and the
  // next answer is the robot's own pose, whatever the frame asks for.
  for (int i = 0; i < 6; ++i) ASSERT_EQ(r.link->send(r.motion(0, 5, 0)), SendStatus::sent);
  ASSERT_TRUE(r.deliver());
  ASSERT_EQ(r.link->condition(), RobotCondition::tracking_lost);
  ASSERT_EQ(r.link->send(r.motion(0, 5, 0)), SendStatus::sent);
  ASSERT_TRUE(r.robot.wait_for_replies(7, 2000ms));
  const abb::egm::EgmSensor last = r.robot.replies().back().message;  // replies() is a copy
  const auto& held = last.planned().cartesian().pos();
  EXPECT_NEAR(held.x(), 800.0, 1e-9);
  EXPECT_NEAR(held.y(), 0.0, 1e-9);
  EXPECT_NEAR(held.z(), 1000.0, 1e-9);
}

TEST(EgmRobotLink, TheRobotsConditionComesFromItsNewestMessage) {
  Rig r;
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->condition(), RobotCondition::ok);
  r.robot.edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_mcistate()->set_state(abb::egm::EgmMCIState::MCI_STOPPED);
  });
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->condition(), RobotCondition::egm_stopped);
  EXPECT_EQ(r.link->latest_status().frame.flags, 0u);
  r.robot.edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_mcistate()->set_state(abb::egm::EgmMCIState::MCI_ERROR);
  });
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->condition(), RobotCondition::egm_stopped);
  r.robot.edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_mcistate()->set_state(abb::egm::EgmMCIState::MCI_RUNNING);
    m.mutable_motorstate()->set_state(abb::egm::EgmMotorState::MOTORS_OFF);
  });
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->condition(), RobotCondition::motors_off);
  r.robot.edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_motorstate()->set_state(abb::egm::EgmMotorState::MOTORS_ON);
    m.mutable_rapidexecstate()->set_state(abb::egm::EgmRapidCtrlExecState::RAPID_STOPPED);
  });
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->condition(), RobotCondition::rapid_stopped);
  r.robot.edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_rapidexecstate()->set_state(abb::egm::EgmRapidCtrlExecState::RAPID_RUNNING);
    // 25 mm from the reference (800, 0, 1000): beyond max_tracking_error_mm 20.
    m.mutable_feedback()->mutable_cartesian()->mutable_pos()->set_y(25);
  });
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->condition(), RobotCondition::tracking_lost);
  r.robot.edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_feedback()->mutable_cartesian()->mutable_pos()->set_y(15);
  });
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->condition(), RobotCondition::ok);
}

TEST(EgmRobotLink, SeqnoGapsAreCountedAndBeyondTheLimitAreTheRobotsCondition) {
  Rig r;  // max_seqno_gap 3
  r.robot.set_next_seqno(9);
  ASSERT_TRUE(r.deliver());    // 9 proposes, 10 confirms
  r.robot.set_next_seqno(13);  // 11, 12 lost: a jump of 3, within the limit
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->stats().seq_gaps, 1u);
  EXPECT_EQ(r.link->stats().messages_lost, 2u);
  EXPECT_EQ(r.link->condition(), RobotCondition::ok);
  r.robot.set_next_seqno(17);  // a jump of 4
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->stats().messages_lost, 5u);
  EXPECT_EQ(r.link->condition(), RobotCondition::messages_lost);
  ASSERT_TRUE(r.deliver());  // 18
  EXPECT_EQ(r.link->condition(), RobotCondition::ok);
  r.robot.set_next_seqno(12);  // older than the newest: a reordered datagram, ignored
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->stats().status_frames, 4u);
  EXPECT_EQ(r.link->stats().seq_echoes, 1u);
}

TEST(EgmRobotLink, SeqnoWrapsAroundWithoutAGap) {
  Rig r;
  r.robot.set_next_seqno(0xFFFFFFFFu);
  ASSERT_TRUE(r.deliver());
  ASSERT_TRUE(r.deliver());  // seqno 0
  EXPECT_EQ(r.link->stats().seq_gaps, 0u);
  EXPECT_EQ(r.link->stats().status_frames, 2u);
}

TEST(EgmRobotLink, DatagramsFromAnotherAddressAreCountedAndIgnored) {
  Rig r;
  fakes::FakeEgmRobot stranger("127.0.0.2");
  stranger.set_target_port(r.link->local_port());
  stranger.send_now();
  ASSERT_TRUE(drive_until(*r.link, [&] { return r.link->stats().foreign_datagrams == 1; }));
  EXPECT_EQ(r.link->state(), LinkState::disconnected);
  EXPECT_EQ(r.link->stats().status_frames, 0u);
  EXPECT_NE(std::string(r.link->last_error()).find("127.0.0.2"), std::string::npos)
      << r.link->last_error();
  EXPECT_NE(std::string(r.link->last_error()).find("not robot.host '127.0.0.1'"),
            std::string::npos);
}

TEST(EgmRobotLink, GarbageAndWrongMessagesAreCountedNamedAndIgnored) {
  Rig r;
  ASSERT_TRUE(r.deliver());
  const std::uint64_t frames = r.link->stats().status_frames;
  r.robot.send_raw(std::string("\x0A\x05\x08", 3));  // truncated header
  ASSERT_TRUE(drive_until(*r.link, [&] { return r.link->stats().bad_datagrams == 1; }));
  EXPECT_NE(std::string(r.link->last_error()).find("truncated"), std::string::npos)
      << r.link->last_error();
  r.robot.edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_header()->set_mtype(abb::egm::EgmHeader::MSGTYPE_CORRECTION);
  });
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->stats().bad_datagrams, 2u);
  EXPECT_NE(std::string(r.link->last_error()).find("MSGTYPE_DATA"), std::string::npos);
  r.robot.edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_header()->set_mtype(abb::egm::EgmHeader::MSGTYPE_DATA);
    m.mutable_feedback()->clear_cartesian();
  });
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->stats().bad_datagrams, 3u);
  EXPECT_NE(std::string(r.link->last_error()).find("feedBack.cartesian"), std::string::npos);
  EXPECT_EQ(r.link->stats().status_frames, frames);
  EXPECT_EQ(r.link->state(), LinkState::connected);
}

TEST(EgmRobotLink, SilenceEndsTheSessionAndTheNextMessageStartsANewOne) {
  EgmLinkOptions o = loopback_options();
  o.timeout_s = 0.2;
  Rig r(o);
  ASSERT_TRUE(r.deliver());
  ASSERT_EQ(r.link->send(r.motion(5, 0, 0)), SendStatus::sent);
  ASSERT_TRUE(drive_until(*r.link, [&] { return r.link->state() == LinkState::disconnected; }));
  EXPECT_NE(std::string(r.link->last_error()).find("no EgmRobot"), std::string::npos);
  EXPECT_EQ(r.link->send(r.motion(1, 0, 0)), SendStatus::not_connected);
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->state(), LinkState::connected);
  EXPECT_EQ(r.link->stats().connects, 2u);
  // The new session starts from the robot's planned pose again, and its seqno from 1.
  ASSERT_EQ(r.link->send(r.motion(1, 0, 0)), SendStatus::sent);
  ASSERT_TRUE(r.robot.wait_for_replies(2, 2000ms));
  const auto reply = r.robot.replies()[1].message;
  EXPECT_EQ(reply.header().seqno(), 1u);
  EXPECT_NEAR(reply.planned().cartesian().pos().x(), 799.0, 1e-5);
}

TEST(EgmRobotLink, SilenceDuringAFloodOfStrangersIsNamedAsTheCause) {
  // The robot falls silent while another address keeps sending: the session ends on the
  // timeout, and that is what last_error() says, not the last stranger's datagram.
  EgmLinkOptions o = loopback_options();
  o.timeout_s = 0.2;
  Rig r(o);
  fakes::FakeEgmRobot stranger("127.0.0.2");
  stranger.set_target_port(r.link->local_port());
  ASSERT_TRUE(r.deliver());
  stranger.stream_every(2ms);
  ASSERT_TRUE(drive_until(*r.link, [&] { return r.link->state() == LinkState::disconnected; }));
  // More strangers' datagrams after the end: the cause stays.
  const std::uint64_t foreign = r.link->stats().foreign_datagrams;
  ASSERT_TRUE(drive_until(*r.link, [&] { return r.link->stats().foreign_datagrams > foreign; }));
  stranger.stop_streaming();
  EXPECT_NE(std::string(r.link->last_error()).find("no EgmRobot from the robot"), std::string::npos)
      << r.link->last_error();
  // A new session clears it; a stranger's datagram is then what there is to say.
  ASSERT_TRUE(r.deliver());
  EXPECT_EQ(r.link->state(), LinkState::connected);
  EXPECT_STREQ(r.link->last_error(), "");
  const std::uint64_t before = r.link->stats().foreign_datagrams;
  stranger.send_now();
  ASSERT_TRUE(drive_until(*r.link, [&] { return r.link->stats().foreign_datagrams > before; }));
  EXPECT_NE(std::string(r.link->last_error()).find("127.0.0.2"), std::string::npos)
      << r.link->last_error();
}

TEST(EgmRobotLink, EachMessageIsTheRobotSync) {
  Rig r;
  RobotSync sync(*r.link);
  r.robot.stream_every(4ms);
  int ok = 0;
  for (int i = 0; i < 50; ++i) {
    const SyncEvent e = sync.wait(util::monotonic_now_ns() + 2000 * ms);
    if (e.status == SyncStatus::ok) ++ok;
    if (r.link->state() == LinkState::connected) r.link->send(r.motion(0.1f, 0, 0));
  }
  r.robot.stop_streaming();
  EXPECT_EQ(ok, 50);
  EXPECT_GE(r.link->stats().kernel_stamped_frames, 1u);
  EXPECT_TRUE(r.robot.wait_for_replies(50, 2000ms));
}

TEST(EgmRobotLink, BadOptionsAndABusyPortAreOneClearMessage) {
  runtime::EgmTarget model;
  EgmLinkOptions o = loopback_options();
  o.host = "";
  EXPECT_NE(EgmRobotLink::open(o, model).error().find("robot.host: empty"), std::string::npos);
  o = loopback_options();
  o.host = "no-such-host.invalid";
  EXPECT_NE(EgmRobotLink::open(o, model).error().find("cannot resolve"), std::string::npos);
  util::Result<std::unique_ptr<EgmRobotLink>> first = EgmRobotLink::open(loopback_options(), model);
  ASSERT_TRUE(first.ok());
  const std::unique_ptr<EgmRobotLink> held = first.take();
  o = loopback_options();
  o.port = held->local_port();
  const std::string busy = EgmRobotLink::open(o, model).error();
  EXPECT_NE(busy.find("robot.egm.port: cannot listen on UDP 127.0.0.1:" +
                      std::to_string(held->local_port())),
            std::string::npos)
      << busy;
  o = loopback_options();
  o.listen_address = "::1";  // robot.host is IPv4
  EXPECT_NE(EgmRobotLink::open(o, model).error().find("'::1' is no IPv4 address"),
            std::string::npos);
}

TEST(EgmRobotLink, ItListensOnlyWhereTheRobotIsReached) {
  // robot.host 127.0.0.1: by default the link binds 127.0.0.1 alone, so another link can take
  // the same port on 127.0.0.2; with listen_address 0.0.0.0 it holds the port everywhere.
  runtime::EgmTarget model;
  util::Result<std::unique_ptr<EgmRobotLink>> routed =
      EgmRobotLink::open(loopback_options(), model);
  ASSERT_TRUE(routed.ok()) << routed.error();
  EgmLinkOptions beside = loopback_options();
  beside.port = routed.value()->local_port();
  beside.listen_address = "127.0.0.2";
  EXPECT_TRUE(EgmRobotLink::open(beside, model).ok()) << "the port is free on 127.0.0.2";
  EgmLinkOptions any = loopback_options();
  any.listen_address = "0.0.0.0";
  util::Result<std::unique_ptr<EgmRobotLink>> everywhere = EgmRobotLink::open(any, model);
  ASSERT_TRUE(everywhere.ok()) << everywhere.error();
  beside.port = everywhere.value()->local_port();
  EXPECT_FALSE(EgmRobotLink::open(beside, model).ok()) << "0.0.0.0 holds it on 127.0.0.2 too";
}

}  // namespace
}  // namespace contourd::io
