#include "contourd/runtime/state_machine.hpp"

#include <gtest/gtest.h>

namespace contourd::runtime {
namespace {

Observation connected_neutral() {
  Observation o;
  o.link_connected = true;
  o.joystick_neutral = true;
  return o;
}

TEST(StateMachine, StartsWaitingForTheRobotAndSendsNoMotion) {
  StateMachine m(false);
  const Decision d = m.step(Observation{});
  EXPECT_EQ(d.state, State::waiting_for_robot);
  EXPECT_FALSE(d.motion);
  EXPECT_EQ(d.fault, Fault::none);  // no robot yet is not a fault
}

TEST(StateMachine, RunsOnlyAfterNeutralOnAConnectedLink) {
  StateMachine m(false);
  Observation o = connected_neutral();
  o.new_connection = true;
  EXPECT_EQ(m.step(o).state, State::ready);  // the connection cycle itself: not yet
  o.new_connection = false;
  o.joystick_neutral = false;  // stick deflected: no jump-start
  EXPECT_EQ(m.step(o).state, State::ready);
  o.joystick_neutral = true;
  const Decision d = m.step(o);
  EXPECT_EQ(d.state, State::running);
  EXPECT_TRUE(d.motion);
  EXPECT_TRUE(d.reset_controllers);
}

TEST(StateMachine, ARobotThatCannotMoveKeepsItReady) {
  StateMachine m(false);
  Observation o = connected_neutral();
  o.robot_ready = false;  // e.g. EGM activated, its movement not started
  EXPECT_EQ(m.step(o).state, State::ready);
  EXPECT_EQ(m.step(o).state, State::ready);
  EXPECT_FALSE(m.step(o).motion);
  o.robot_ready = true;
  EXPECT_EQ(m.step(o).state, State::running);
}

TEST(StateMachine, DryRunNeverSetsMotion) {
  StateMachine m(true);
  const Observation o = connected_neutral();
  m.step(o);
  const Decision d = m.step(o);
  EXPECT_EQ(d.state, State::running);
  EXPECT_FALSE(d.motion);
}

TEST(StateMachine, FaultLatchesStopsAndNeedsADeliberateReset) {
  StateMachine m(false);
  Observation o = connected_neutral();
  m.step(o);
  ASSERT_EQ(m.step(o).state, State::running);
  o.fault = Fault::sensor_unreadable;
  Decision d = m.step(o);
  EXPECT_EQ(d.state, State::fault);
  EXPECT_EQ(d.fault, Fault::sensor_unreadable);
  EXPECT_TRUE(d.send_stop);
  EXPECT_TRUE(d.entered_fault);
  EXPECT_FALSE(d.motion);
  // The cause goes away: still latched.
  o.fault = Fault::none;
  for (int i = 0; i < 10; ++i) {
    d = m.step(o);
    EXPECT_EQ(d.state, State::fault);
    EXPECT_FALSE(d.send_stop);  // STOP once, on entry
  }
  // A reset while the stick is deflected is refused.
  o.reset_request = true;
  o.joystick_neutral = false;
  EXPECT_EQ(m.step(o).state, State::fault);
  // A reset while the cause persists is refused.
  o.joystick_neutral = true;
  o.fault = Fault::contact_lost;
  EXPECT_EQ(m.step(o).fault, Fault::sensor_unreadable);  // the first reason stays latched
  o.fault = Fault::none;
  d = m.step(o);
  EXPECT_EQ(d.state, State::ready);
  EXPECT_EQ(d.fault, Fault::none);
  o.reset_request = false;
  EXPECT_EQ(m.step(o).state, State::running);
}

TEST(StateMachine, LinkLostWhileRunningIsAFault) {
  StateMachine m(false);
  Observation o = connected_neutral();
  m.step(o);
  m.step(o);
  o.link_connected = false;
  const Decision d = m.step(o);
  EXPECT_EQ(d.state, State::fault);
  EXPECT_EQ(d.fault, Fault::link_down);
  EXPECT_FALSE(d.send_stop);  // nothing to send it on
}

TEST(StateMachine, LinkLostWhileReadyWaitsAgain) {
  StateMachine m(false);
  Observation o = connected_neutral();
  o.joystick_neutral = false;
  m.step(o);
  o.link_connected = false;
  EXPECT_EQ(m.step(o).state, State::waiting_for_robot);
}

TEST(StateMachine, ReplugModeChangeOrReconnectNeedNeutralAgain) {
  for (int which = 0; which < 3; ++which) {
    StateMachine m(false);
    Observation o = connected_neutral();
    m.step(o);
    ASSERT_EQ(m.step(o).state, State::running);
    o.joystick_neutral = false;
    o.joystick_replugged = which == 0;
    o.mode_changed = which == 1;
    o.new_connection = which == 2;
    EXPECT_EQ(m.step(o).state, State::ready) << which;
    o.joystick_replugged = o.mode_changed = o.new_connection = false;
    EXPECT_EQ(m.step(o).state, State::ready) << which;  // still deflected
    o.joystick_neutral = true;
    EXPECT_EQ(m.step(o).state, State::running) << which;
  }
}

}  // namespace
}  // namespace contourd::runtime
