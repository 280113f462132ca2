// SdlJoystick through the real SDL path: virtual sticks are plugged, moved and unplugged on the
// joystick's SDL thread, and the published JoystickState is checked after each change.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "contourd/io/sdl_joystick.hpp"
#include "joystick_rig.hpp"

namespace contourd::io {
namespace {

using ::testing::HasSubstr;
using testing::JoystickRig;
using testing::ManualClock;
using testing::stick_config;

std::string name_of(const SdlJoystickStatus& s) { return s.device_name.data(); }

TEST(SdlAxis, NormalisationEndsAreExact) {
  EXPECT_EQ(normalise_sdl_axis(-32768), -1.0);
  EXPECT_EQ(normalise_sdl_axis(32767), 1.0);
  EXPECT_EQ(normalise_sdl_axis(0), 0.0);
  EXPECT_EQ(normalise_sdl_axis(-16384), -0.5);
  EXPECT_EQ(normalise_sdl_axis(16384), 16384.0 / 32767.0);
}

TEST(SdlAxis, FromNormalisedIsTheInverse) {
  EXPECT_EQ(sdl_axis_from_normalised(-1.0), -32768);
  EXPECT_EQ(sdl_axis_from_normalised(1.0), 32767);
  EXPECT_EQ(sdl_axis_from_normalised(0.0), 0);
  EXPECT_EQ(sdl_axis_from_normalised(-0.5), -16384);
  EXPECT_EQ(sdl_axis_from_normalised(0.25), 8192);  // 8191.75 rounded
  EXPECT_EQ(sdl_axis_from_normalised(2.0), 32767);  // clamped
  EXPECT_EQ(sdl_axis_from_normalised(-3.0), -32768);
  for (double j : {-0.9, -0.123, 0.001, 0.5, 0.777}) {
    EXPECT_NEAR(normalise_sdl_axis(sdl_axis_from_normalised(j)), j, 0.5 / 32767.0) << j;
  }
}

TEST(SdlJoystick, NothingPluggedIsDisconnectedAndNeutral) {
  JoystickRig rig(stick_config("Contour Test"));
  const JoystickState s = rig.js.latest();
  EXPECT_FALSE(s.connected);
  EXPECT_EQ(s.generation, 0u);
  EXPECT_EQ(s.jx, 0.0);
  EXPECT_EQ(s.jy, 0.0);
  EXPECT_FALSE(s.enable);
  EXPECT_FALSE(s.reset);
  EXPECT_FALSE(rig.js.status().connected);
  EXPECT_EQ(rig.js.status().refused_count, 0u);
}

TEST(SdlJoystick, ReadsAxisExtremesExactly) {
  JoystickRig rig(stick_config("Contour Test"));
  const auto stick = rig.plug("Contour Test Stick", 2, 2);
  rig.set_axis(stick, 0, -32768);
  rig.set_axis(stick, 1, 32767);
  JoystickState s = rig.js.latest();
  EXPECT_TRUE(s.connected);
  EXPECT_EQ(s.jx, -1.0);
  EXPECT_EQ(s.jy, 1.0);
  rig.set_axis(stick, 0, 32767);
  rig.set_axis(stick, 1, -16384);
  s = rig.js.latest();
  EXPECT_EQ(s.jx, 1.0);
  EXPECT_EQ(s.jy, -0.5);
}

TEST(SdlJoystick, InvertsTheConfiguredAxes) {
  auto c = stick_config("Contour Test");
  c.invert_x = true;
  JoystickRig rig(c);
  const auto stick = rig.plug("Contour Test Stick", 2, 2);
  rig.set_axis(stick, 0, -32768);
  rig.set_axis(stick, 1, 16384);
  const JoystickState s = rig.js.latest();
  EXPECT_EQ(s.jx, 1.0);
  EXPECT_EQ(s.jy, 16384.0 / 32767.0);  // not inverted
}

TEST(SdlJoystick, InvertsYByDefault) {
  SdlJoystickOptions c;  // the shipped defaults: invert_y = true, invert_x = false
  c.device = "Contour Test";
  JoystickRig rig(c);
  const auto stick = rig.plug("Contour Test Stick", 2, 2);
  rig.set_axis(stick, 0, -16384);
  rig.set_axis(stick, 1, -32768);  // stick pushed forward reads negative
  const JoystickState s = rig.js.latest();
  EXPECT_EQ(s.jx, -0.5);
  EXPECT_EQ(s.jy, 1.0);
}

TEST(SdlJoystick, MapsTheConfiguredAxes) {
  auto c = stick_config("Contour Test");
  c.axis_x = 2;
  c.axis_y = 0;
  JoystickRig rig(c);
  const auto stick = rig.plug("Contour Test Stick", 3, 2);
  rig.set_axis(stick, 0, 1000);
  rig.set_axis(stick, 1, 5000);
  rig.set_axis(stick, 2, -8192);
  const JoystickState s = rig.js.latest();
  EXPECT_EQ(s.jx, -0.25);
  EXPECT_EQ(s.jy, 1000.0 / 32767.0);
}

TEST(SdlJoystick, ReadsTheEnableAndResetButtons) {
  auto c = stick_config("Contour Test");
  c.enable_button = 3;
  c.reset_button = 1;
  JoystickRig rig(c);
  const auto stick = rig.plug("Contour Test Stick", 2, 4);
  rig.set_button(stick, 3, true);
  EXPECT_TRUE(rig.js.latest().enable);
  EXPECT_FALSE(rig.js.latest().reset);
  rig.set_button(stick, 1, true);
  EXPECT_TRUE(rig.js.latest().enable);
  EXPECT_TRUE(rig.js.latest().reset);
  rig.set_button(stick, 3, false);
  EXPECT_FALSE(rig.js.latest().enable);
  EXPECT_TRUE(rig.js.latest().reset);
  rig.set_button(stick, 1, false);
  rig.set_button(stick, 0, true);  // other buttons mean nothing
  rig.set_button(stick, 2, true);
  EXPECT_FALSE(rig.js.latest().enable);
  EXPECT_FALSE(rig.js.latest().reset);
}

TEST(SdlJoystick, HotPlugCountsGenerationsAndZeroesAtOnceOnUnplug) {
  JoystickRig rig(stick_config("Contour Test"));
  auto stick = rig.plug("Contour Test Stick", 2, 2);
  JoystickState s = rig.js.latest();
  EXPECT_TRUE(s.connected);
  EXPECT_EQ(s.generation, 1u);
  EXPECT_EQ(name_of(rig.js.status()), "Contour Test Stick");
  EXPECT_EQ(rig.js.status().generation, 1u);

  rig.set_axis(stick, 0, -32768);
  rig.set_axis(stick, 1, 32767);
  rig.set_button(stick, 0, true);
  rig.set_button(stick, 1, true);
  s = rig.js.latest();
  ASSERT_EQ(s.jx, -1.0);
  ASSERT_TRUE(s.enable);

  rig.unplug(stick);  // the state published right after the unplug
  s = rig.js.latest();
  EXPECT_FALSE(s.connected);
  EXPECT_EQ(s.jx, 0.0);
  EXPECT_EQ(s.jy, 0.0);
  EXPECT_FALSE(s.enable);
  EXPECT_FALSE(s.reset);
  EXPECT_EQ(s.generation, 1u);
  EXPECT_FALSE(rig.js.status().connected);
  EXPECT_EQ(name_of(rig.js.status()), "");

  stick = rig.plug("Contour Test Stick", 2, 2);
  s = rig.js.latest();
  EXPECT_TRUE(s.connected);
  EXPECT_EQ(s.generation, 2u);
  EXPECT_EQ(s.jx, 0.0);  // a fresh device at rest, not the old deflection
  EXPECT_FALSE(s.enable);
}

TEST(SdlJoystick, ADeviceWhoseNameDoesNotMatchIsNotOpened) {
  JoystickRig rig(stick_config("Contour"));
  const auto other = rig.plug("Other Pad", 2, 2);
  EXPECT_FALSE(rig.js.latest().connected);
  EXPECT_EQ(rig.js.latest().generation, 0u);
  SdlJoystickStatus st = rig.js.status();
  EXPECT_EQ(st.refused_count, 1u);
  EXPECT_EQ(std::string(st.last_refused_name.data()), "Other Pad");

  rig.plug("Contour Stick", 2, 2);
  rig.set_axis(other, 0, 32767);  // must not reach the state
  const JoystickState s = rig.js.latest();
  EXPECT_TRUE(s.connected);
  EXPECT_EQ(s.generation, 1u);
  EXPECT_EQ(s.jx, 0.0);
  st = rig.js.status();
  EXPECT_EQ(name_of(st), "Contour Stick");
  EXPECT_EQ(st.refused_count, 1u);
}

TEST(SdlJoystick, ChosenByIndexReportsTheDeviceName) {
  JoystickRig rig(stick_config("1"));
  EXPECT_EQ(rig.js.selection_description(), "SDL device index 1");
  rig.plug("First Pad", 2, 2);  // index 0
  EXPECT_FALSE(rig.js.latest().connected);
  EXPECT_EQ(rig.js.status().refused_count, 1u);
  const auto second = rig.plug("Second Pad", 2, 2);  // index 1
  rig.set_axis(second, 1, -32768);
  const JoystickState s = rig.js.latest();
  EXPECT_TRUE(s.connected);
  EXPECT_EQ(s.jy, -1.0);
  EXPECT_EQ(name_of(rig.js.status()), "Second Pad");
}

TEST(SdlJoystick, ADeviceWithTooFewControlsIsNotOpened) {
  auto c = stick_config("Contour");
  c.axis_y = 2;  // needs three axes
  JoystickRig rig(c);
  rig.plug("Contour Two Axes", 2, 2);
  EXPECT_FALSE(rig.js.latest().connected);
  EXPECT_EQ(std::string(rig.js.status().last_refused_name.data()), "Contour Two Axes");
  rig.plug("Contour Three Axes", 3, 2);
  EXPECT_TRUE(rig.js.latest().connected);
  EXPECT_EQ(name_of(rig.js.status()), "Contour Three Axes");
}

TEST(SdlJoystick, ASecondMatchingDeviceTakesOverAfterUnplug) {
  JoystickRig rig(stick_config("Contour"));
  const auto a = rig.plug("Contour A", 2, 2);
  const auto b = rig.plug("Contour B", 2, 2);
  EXPECT_EQ(name_of(rig.js.status()), "Contour A");
  EXPECT_EQ(rig.js.status().refused_count, 1u);  // B: already using A
  rig.set_axis(b, 0, 32767);
  EXPECT_EQ(rig.js.latest().jx, 0.0);  // still reading A

  rig.unplug(a);
  const JoystickState s = rig.js.latest();
  EXPECT_TRUE(s.connected);
  EXPECT_EQ(s.generation, 2u);
  EXPECT_EQ(s.jx, 1.0);
  EXPECT_EQ(name_of(rig.js.status()), "Contour B");
}

TEST(SdlJoystick, StampsEachStateWithTheClock) {
  ManualClock clock;
  JoystickRig rig(stick_config("Contour"), clock.function());
  clock.set_ns(123'456'789);
  rig.step();
  EXPECT_EQ(rig.js.latest().t_ns, 123'456'789);
}

TEST(SdlJoystick, RunOnSdlThreadRethrowsAndKeepsRunning) {
  JoystickRig rig(stick_config("Contour"));
  EXPECT_THROW(rig.js.run_on_sdl_thread([] { throw std::runtime_error("boom"); }),
               std::runtime_error);
  rig.plug("Contour Stick", 2, 2);
  EXPECT_TRUE(rig.js.latest().connected);
}

TEST(SdlJoystick, OnlyOneInstanceAtATime) {
  {
    util::Result<std::unique_ptr<SdlJoystick>> first = SdlJoystick::open(stick_config("Contour"));
    ASSERT_TRUE(first.ok()) << first.error();
    const util::Result<std::unique_ptr<SdlJoystick>> second =
        SdlJoystick::open(stick_config("Contour"));
    EXPECT_FALSE(second.ok());
    EXPECT_EQ(second.error(), "joystick: another SdlJoystick exists; SDL allows one per process");
  }
  // The slot is free once the first is gone.
  util::Result<std::unique_ptr<SdlJoystick>> again = SdlJoystick::open(stick_config("Contour"));
  ASSERT_TRUE(again.ok()) << again.error();
  EXPECT_FALSE(again.take()->latest().connected);
}

std::string config_error(const SdlJoystickOptions& c) {
  const util::Result<std::unique_ptr<SdlJoystick>> opened = SdlJoystick::open(c);
  return opened.ok() ? "(accepted)" : opened.error();
}

TEST(SdlJoystick, RejectsABadConfigNamingTheKey) {
  auto c = stick_config("Contour");
  c.axis_x = -1;
  EXPECT_EQ(config_error(c), "joystick.axis_x = -1; allowed: 0 .. 255");
  c = stick_config("Contour");
  c.reset_button = 256;
  EXPECT_EQ(config_error(c), "joystick.reset_button = 256; allowed: 0 .. 255");
  c = stick_config("Contour");
  c.axis_y = 0;
  EXPECT_THAT(config_error(c), HasSubstr("joystick.axis_x and joystick.axis_y are both 0"));
  c = stick_config("Contour");
  c.reset_button = 0;
  EXPECT_THAT(config_error(c),
              HasSubstr("joystick.enable_button and joystick.reset_button are both 0"));
  EXPECT_THAT(config_error(stick_config("")), HasSubstr("joystick.device: empty"));
  EXPECT_THAT(config_error(stick_config("123456")), HasSubstr("joystick.device: index 123456"));
  c = stick_config("Contour");
  c.source = JoystickSource::script;
  EXPECT_THAT(config_error(c), HasSubstr("joystick.script: empty"));
  c.script = {{0.0, 0.0, 0.0, false}, {1.0, 2.0, 0.0, true}};
  EXPECT_THAT(config_error(c), HasSubstr("joystick.script[1]: jx = 2"));
}

}  // namespace
}  // namespace contourd::io
