// The cycle with the EGM link against a FakeEgmRobot over UDP: it moves the robot's reference,
// and every EGM fault, injected through the fake, stops tangential motion in the cycle that
// detects it, sends a reference that holds the robot where its feedback says it is (EGM's
// STOP), logs one line with the cause, marks the telemetry row and stays latched.
#include <gtest/gtest.h>

#include <cmath>

#include "cycle_rig.hpp"

namespace contourd::runtime {
namespace {

class EgmFaultInjection : public CycleRig {
 protected:
  EgmFaultInjection() : CycleRig(config::RobotInterface::egm) {
    // The fake robot stays at its feedback pose (800, 0, 1000) while the references move away
    // from it, so that a reference back at the feedback is EGM's STOP and nothing else.
    egm_robot_->follow(false);
    cfg_.robot.egm.max_tracking_error_mm = 1000;
    build();
  }

  static double distance_to_feedback(const abb::egm::EgmSensor& m) {
    const auto& p = m.planned().cartesian().pos();
    return std::hypot(p.x() - 800.0, p.y() - 0.0, p.z() - 1000.0);
  }

  /// Running, and the references have moved away from the robot's feedback.
  void reach_moving() {
    reach_running();
    for (int i = 0; i < 10; ++i) pulse_cycle();
    ASSERT_TRUE(egm_robot_->wait_for_replies(5, 2s));
    ASSERT_GT(distance_to_feedback(egm_robot_->replies().back().message), 0.1)
        << "programmed motion moved the reference";
  }

  void expect_latched(Fault expected, const std::function<void()>& inject, int max_cycles = 400) {
    const std::size_t replies_before = egm_robot_->reply_count();
    const std::uint64_t sent_before = cycle_->stats().commands_sent;
    inject();
    TelemetryRecord r;
    for (int i = 0; i < max_cycles && cycle_->state() != State::fault; ++i) r = pulse_cycle();
    expect_fault_recorded(expected, r);
    if (HasFatalFailure()) return;
    // Latched: more cycles do not clear it, and the reference stays at the feedback.
    for (int i = 0; i < 3; ++i) {
      const TelemetryRecord after = pulse_cycle();
      EXPECT_EQ(after.state, State::fault);
      EXPECT_FALSE(after.motion);
    }
    if (link_->state() == io::LinkState::connected) {
      // Every reference sent since the injection, the last ones too: the fake's receiving
      // thread may lag the cycle on a busy machine.
      const std::uint64_t sent = cycle_->stats().commands_sent - sent_before;
      ASSERT_TRUE(egm_robot_->wait_for_replies(replies_before + sent, 2s));
      const auto replies = egm_robot_->replies();
      bool held = false;
      for (std::size_t i = replies_before; i < replies.size(); ++i) {
        held |= distance_to_feedback(replies[i].message) < 1e-9;
      }
      EXPECT_TRUE(held) << "a reference at the robot's feedback (EGM's STOP) went out";
      EXPECT_LT(distance_to_feedback(replies.back().message), 1e-9) << "and stays there";
    }
  }
};

TEST_F(EgmFaultInjection, TheCycleMovesTheReferenceAndTheStatusIsTheFeedback) {
  reach_moving();
  const auto replies = egm_robot_->replies();
  // Programmed motion along +x of the plate; the tool points down, so the reference moves
  // along base -x, away from 800 mm, a little further each cycle.
  const double x_first = replies.front().message.planned().cartesian().pos().x();
  const double x_last = replies.back().message.planned().cartesian().pos().x();
  EXPECT_LT(x_last, x_first);
  EXPECT_FLOAT_EQ(link_->latest_status().frame.x_mm, 800.0f);
  ASSERT_TRUE(egm_robot_->wait_for_replies(link_->stats().last_sent_seq, 2s));
  EXPECT_EQ(egm_robot_->replies().back().message.header().seqno(), link_->stats().last_sent_seq);
}

TEST_F(EgmFaultInjection, EgmSessionStopped) {
  reach_moving();
  expect_latched(Fault::egm_stopped, [&] {
    egm_robot_->edit_template([](abb::egm::EgmRobot& m) {
      m.mutable_mcistate()->set_state(abb::egm::EgmMCIState::MCI_STOPPED);
    });
  });
}

TEST_F(EgmFaultInjection, EgmSessionError) {
  reach_moving();
  expect_latched(Fault::egm_stopped, [&] {
    egm_robot_->edit_template([](abb::egm::EgmRobot& m) {
      m.mutable_mcistate()->set_state(abb::egm::EgmMCIState::MCI_ERROR);
    });
  });
}

TEST_F(EgmFaultInjection, MotorsOff) {
  reach_moving();
  expect_latched(Fault::motors_off, [&] {
    egm_robot_->edit_template([](abb::egm::EgmRobot& m) {
      m.mutable_motorstate()->set_state(abb::egm::EgmMotorState::MOTORS_OFF);
    });
  });
}

TEST_F(EgmFaultInjection, RapidStopped) {
  reach_moving();
  expect_latched(Fault::rapid_stopped, [&] {
    egm_robot_->edit_template([](abb::egm::EgmRobot& m) {
      m.mutable_rapidexecstate()->set_state(abb::egm::EgmRapidCtrlExecState::RAPID_STOPPED);
    });
  });
}

TEST_F(EgmFaultInjection, TrackingLost) {
  cfg_.robot.egm.max_tracking_error_mm = 3;
  build();
  reach_running();
  // The robot does not follow: the reference walks away from it until it is 3 mm off.
  expect_latched(Fault::tracking_lost, [] {});
}

TEST_F(EgmFaultInjection, MessagesLost) {
  reach_moving();
  expect_latched(Fault::messages_lost, [&] { egm_robot_->set_next_seqno(1000); });
  EXPECT_GT(link_->stats().messages_lost, 900u);
}

TEST_F(EgmFaultInjection, TheRobotFallsSilent) {
  reach_moving();
  // No EgmRobot for robot.egm.timeout_s (0.1 s): the session ends, a link_down.
  expect_latched(Fault::link_down, [&] { egm_streaming_ = false; });
  EXPECT_NE(std::string(link_->last_error()).find("no EgmRobot"), std::string::npos);
}

TEST_F(EgmFaultInjection, NotTheRobotsStateBeforeRunning) {
  // The RAPID program has activated EGM but not started the movement: no fault, no motion.
  egm_robot_->edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_mcistate()->set_state(abb::egm::EgmMCIState::MCI_STOPPED);
  });
  inputs_.reset_request.store(false);
  TelemetryRecord r;
  for (int i = 0; i < 20; ++i) r = pulse_cycle();
  EXPECT_EQ(r.state, State::ready);
  EXPECT_EQ(r.fault, Fault::none);
  EXPECT_FALSE(r.motion);
  // Once the movement runs, so does the cycle.
  egm_robot_->edit_template([](abb::egm::EgmRobot& m) {
    m.mutable_mcistate()->set_state(abb::egm::EgmMCIState::MCI_RUNNING);
  });
  for (int i = 0; i < 5 && r.state != State::running; ++i) r = pulse_cycle();
  EXPECT_EQ(r.state, State::running);
}

TEST_F(EgmFaultInjection, StrangersAndGarbageAreLoggedAtMostOnceASecond) {
  reach_moving();
  fakes::FakeEgmRobot stranger("127.0.0.2");
  stranger.set_target_port(static_cast<io::EgmRobotLink&>(*link_).local_port());
  logs();  // drop what start-up logged
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 60; ++i) {
    stranger.send_now();
    egm_robot_->send_raw(std::string("\x0A\x05\x08", 3));
    const TelemetryRecord r = pulse_cycle();
    EXPECT_EQ(r.state, State::running) << "ignored datagrams are no fault";
  }
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  int reports = 0;
  for (const std::string& line : logs()) {
    reports += line.find("datagrams ignored") != std::string::npos;
  }
  EXPECT_GE(reports, 1);
  EXPECT_LE(reports, 1 + static_cast<int>(elapsed_s));
  EXPECT_GE(link_->stats().foreign_datagrams, 59u);
  EXPECT_GE(link_->stats().bad_datagrams, 59u);
}

}  // namespace
}  // namespace contourd::runtime
