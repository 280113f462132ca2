// joystick.source: script: the script plays on an SDL virtual joystick and is read back through the
// real SDL path, at the run time the cycle gives begin_cycle(), so values are checked at exact
// script times whatever the wall clock does.
#include <gtest/gtest.h>

#include <string>

#include "contourd/io/sdl_joystick.hpp"
#include "joystick_rig.hpp"

namespace contourd::io {
namespace {

using testing::JoystickRig;

// What an axis value survives the int16 round trip with (one SDL count).
constexpr double one_count = 1.0 / 32767.0;
constexpr util::Nanos one_second = 1'000'000'000;

SdlJoystickOptions script_config() {
  SdlJoystickOptions c;  // shipped defaults: axes 0/1, invert_y = true, enable 0, reset 1
  c.source = JoystickSource::script;
  c.device = "0";  // ignored by the script source
  c.script = {{0.0, 0.0, 0.0, false}, {1.0, 1.0, -1.0, true}, {2.0, -0.5, 0.5, false}};
  return c;
}

/// The state a cycle at run time `t_s` reads.
JoystickState at(Joystick& js, double t_s) {
  js.begin_cycle(util::seconds_to_ns(t_s));
  return js.read(util::monotonic_now_ns() + 5 * one_second);
}

TEST(SdlJoystickScript, PlaysTheScriptThroughSdlAtTheRunTime) {
  JoystickRig rig(script_config());
  const SdlJoystickStatus st = rig.js.status();
  EXPECT_TRUE(st.connected);
  EXPECT_EQ(std::string(st.device_name.data()), sdl_script_joystick_name);
  EXPECT_EQ(st.generation, 1u);

  JoystickState s = at(rig.js, 0.0);
  EXPECT_TRUE(s.connected);
  EXPECT_FALSE(s.late);
  EXPECT_EQ(s.jx, 0.0);
  EXPECT_EQ(s.jy, 0.0);
  EXPECT_FALSE(s.enable);

  s = at(rig.js, 0.5);  // halfway to (1, -1); enable still that of t = 0
  EXPECT_NEAR(s.jx, 0.5, one_count);
  EXPECT_NEAR(s.jy, -0.5, one_count);
  EXPECT_FALSE(s.enable);

  s = at(rig.js, 1.0);  // the ends of the range come back exactly, inversion included
  EXPECT_EQ(s.jx, 1.0);
  EXPECT_EQ(s.jy, -1.0);
  EXPECT_TRUE(s.enable);

  s = at(rig.js, 1.5);  // (1 + -0.5) / 2, (-1 + 0.5) / 2
  EXPECT_NEAR(s.jx, 0.25, one_count);
  EXPECT_NEAR(s.jy, -0.25, one_count);
  EXPECT_TRUE(s.enable);
  EXPECT_FALSE(s.reset);

  s = at(rig.js, 7.0);  // after the end: holds the last point
  EXPECT_NEAR(s.jx, -0.5, one_count);
  EXPECT_NEAR(s.jy, 0.5, one_count);
  EXPECT_FALSE(s.enable);
  EXPECT_EQ(s.generation, 1u);

  s = at(rig.js, 0.5);  // run time is what counts, not the order of calls nor the wall clock
  EXPECT_NEAR(s.jx, 0.5, one_count);
}

TEST(SdlJoystickScript, TheNextRunTimeIsPlayedAheadSoTheCycleNeedNotWait) {
  // After two cycles 0.25 s apart the pump has also played 0.75 s (through SDL): a cycle at 0.75
  // s finds its stick at once, even with its deadline already passed.
  JoystickRig rig(script_config());
  at(rig.js, 0.25);
  at(rig.js, 0.5);
  rig.js.begin_cycle(util::seconds_to_ns(0.75));
  const JoystickState s = rig.js.read(util::monotonic_now_ns() - 1);
  EXPECT_FALSE(s.late);
  EXPECT_NEAR(s.jx, 0.75, one_count);
  EXPECT_NEAR(s.jy, -0.75, one_count);
  // A run time that was not foreseen is still played, after the pump's next look.
  const JoystickState jump = at(rig.js, 1.5);
  EXPECT_FALSE(jump.late);
  EXPECT_NEAR(jump.jx, 0.25, one_count);
}

TEST(SdlJoystickScript, NeutralAndReleasedBeforeTheFirstCycle) {
  JoystickRig rig(script_config());
  rig.step();
  const JoystickState s = rig.js.latest();
  EXPECT_TRUE(s.connected);  // the script device is open from the start
  EXPECT_EQ(s.jx, 0.0);
  EXPECT_EQ(s.jy, 0.0);
  EXPECT_FALSE(s.enable);
}

TEST(SdlJoystickScript, ReadReturnsAnOlderSampleMarkedLateOnceTheDeadlinePasses) {
  JoystickRig rig(script_config());
  ASSERT_EQ(at(rig.js, 1.0).jx, 1.0);
  rig.js.begin_cycle(util::seconds_to_ns(1.5));
  // A deadline already past: no wait for the pump, the newest state as it is, marked late.
  const JoystickState late = rig.js.read(util::monotonic_now_ns() - 1);
  EXPECT_TRUE(late.late);
  // Once played, the same time reads on time.
  const JoystickState on_time = rig.js.read(util::monotonic_now_ns() + 5 * one_second);
  EXPECT_FALSE(on_time.late);
  EXPECT_NEAR(on_time.jx, 0.25, one_count);
}

TEST(SdlJoystickScript, FollowsTheAxisAndButtonMapping) {
  auto c = script_config();
  c.axis_x = 3;
  c.axis_y = 1;
  c.invert_x = true;
  c.invert_y = false;
  c.enable_button = 4;
  c.reset_button = 2;
  JoystickRig rig(c);
  const JoystickState s = at(rig.js, 1.0);
  EXPECT_EQ(s.jx, 1.0);
  EXPECT_EQ(s.jy, -1.0);
  EXPECT_TRUE(s.enable);
  EXPECT_FALSE(s.reset);
}

TEST(SdlJoystickScript, IgnoresOtherDevices) {
  JoystickRig rig(script_config());
  const auto other = rig.plug("Contour Stick", 2, 2);
  rig.set_axis(other, 0, -32768);
  const JoystickState s = at(rig.js, 1.0);
  EXPECT_EQ(s.jx, 1.0);
  EXPECT_EQ(s.generation, 1u);
  const SdlJoystickStatus st = rig.js.status();
  EXPECT_EQ(std::string(st.device_name.data()), sdl_script_joystick_name);
  EXPECT_EQ(std::string(st.last_refused_name.data()), "Contour Stick");
}

TEST(SdlJoystickScript, AHandHeldStickReadsAtOnceWhateverTheRunTime) {
  JoystickRig rig(testing::stick_config("Contour"));
  const auto stick = rig.plug("Contour Stick", 2, 2);
  rig.set_axis(stick, 0, 32767);
  rig.js.begin_cycle(util::seconds_to_ns(99.0));
  const JoystickState s = rig.js.read(util::monotonic_now_ns() - 1);  // never waits
  EXPECT_FALSE(s.late);
  EXPECT_EQ(s.jx, 1.0);
}

TEST(SdlJoystickScript, PlaysOnTheHighestIndicesSdlNumbers) {
  SdlJoystickOptions c = script_config();
  c.axis_x = max_sdl_control_index;  // the script device gets 256 axes and 256 buttons
  c.axis_y = max_sdl_control_index - 1;
  c.enable_button = max_sdl_control_index;
  c.reset_button = max_sdl_control_index - 1;
  JoystickRig rig(c);
  const JoystickState s = at(rig.js, 1.0);
  EXPECT_TRUE(s.connected);
  EXPECT_EQ(s.jx, 1.0);
  EXPECT_EQ(s.jy, -1.0);
  EXPECT_TRUE(s.enable);
}

TEST(SdlJoystickScript, StopLeavesTheJoystickDisconnected) {
  util::Result<std::unique_ptr<SdlJoystick>> opened = SdlJoystick::open(script_config());
  ASSERT_TRUE(opened.ok()) << opened.error();
  const std::unique_ptr<SdlJoystick> js = opened.take();
  EXPECT_TRUE(js->latest().connected);
  js->stop();
  EXPECT_FALSE(js->latest().connected);
  EXPECT_FALSE(js->latest().enable);
  EXPECT_THROW(js->run_on_sdl_thread([] {}), std::logic_error);
  js->stop();  // idempotent
}

}  // namespace
}  // namespace contourd::io
