// The script's time law, without SDL: linear jx/jy, step enable, neutral before, hold after.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "joystick_script.hpp"

namespace contourd::io {
namespace {

using Script = std::vector<vocabulary::JoystickScriptPoint>;

TEST(JoystickScript, EmptyScriptIsNeutral) {
  const JoystickScriptSample s = sample_joystick_script(Script{}, 3.0);
  EXPECT_EQ(s.jx, 0.0);
  EXPECT_EQ(s.jy, 0.0);
  EXPECT_FALSE(s.enable);
}

TEST(JoystickScript, NeutralAndReleasedBeforeTheFirstPoint) {
  const Script script{{1.0, 0.6, -0.4, true}, {2.0, 0.0, 0.0, false}};
  const JoystickScriptSample s = sample_joystick_script(script, 0.5);
  EXPECT_EQ(s.jx, 0.0);
  EXPECT_EQ(s.jy, 0.0);
  EXPECT_FALSE(s.enable);
}

TEST(JoystickScript, DeflectionIsLinearBetweenPoints) {
  const Script script{{0.0, 0.0, 1.0, false}, {2.0, 0.8, -1.0, false}};
  // t = 0.5: a quarter of the way: jx = 0.8 / 4, jy = 1 - 2 / 4.
  const JoystickScriptSample s = sample_joystick_script(script, 0.5);
  EXPECT_DOUBLE_EQ(s.jx, 0.2);
  EXPECT_DOUBLE_EQ(s.jy, 0.5);
  const JoystickScriptSample at_point = sample_joystick_script(script, 2.0);
  EXPECT_EQ(at_point.jx, 0.8);
  EXPECT_EQ(at_point.jy, -1.0);
}

TEST(JoystickScript, EnableIsAStepHeldUntilTheNextPoint) {
  const Script script{{0.0, 0.0, 0.0, true}, {1.0, 1.0, 0.0, false}, {3.0, 1.0, 0.0, true}};
  EXPECT_TRUE(sample_joystick_script(script, 0.0).enable);
  EXPECT_TRUE(sample_joystick_script(script, 0.999).enable);
  EXPECT_FALSE(sample_joystick_script(script, 1.0).enable);
  EXPECT_FALSE(sample_joystick_script(script, 2.999).enable);
  EXPECT_TRUE(sample_joystick_script(script, 3.0).enable);
}

TEST(JoystickScript, EqualTimesJumpToTheLaterPoint) {
  const Script script{
      {0.0, 0.0, 0.0, false}, {1.0, 0.2, 0.0, false}, {1.0, 0.8, 0.0, true}, {2.0, 0.8, 0.0, true}};
  EXPECT_DOUBLE_EQ(sample_joystick_script(script, 0.5).jx, 0.1);
  const JoystickScriptSample s = sample_joystick_script(script, 1.0);
  EXPECT_EQ(s.jx, 0.8);
  EXPECT_TRUE(s.enable);
}

TEST(JoystickScript, HoldsTheLastPointAfterTheEnd) {
  const Script script{{0.0, 0.0, 0.0, false}, {1.0, -0.3, 0.7, true}};
  const JoystickScriptSample s = sample_joystick_script(script, 100.0);
  EXPECT_EQ(s.jx, -0.3);
  EXPECT_EQ(s.jy, 0.7);
  EXPECT_TRUE(s.enable);
}

std::string validation_error(const Script& script) {
  const util::Status valid = validate_joystick_script(script);
  return valid.ok() ? "(accepted)" : valid.error();
}

TEST(JoystickScript, ValidationNamesThePointAndWhatIsAllowed) {
  EXPECT_EQ(validation_error({{0.0, 0.0, 0.0, false}, {1.0, 1.0, -1.0, true}}), "(accepted)");
  EXPECT_EQ(validation_error({{-0.5, 0.0, 0.0, false}}),
            "joystick.script[0]: t_s = -0.5; allowed: a finite time >= 0 s");
  EXPECT_EQ(validation_error({{0.0, 0.0, 0.0, false}, {NAN, 0.0, 0.0, false}}),
            "joystick.script[1]: t_s = nan; allowed: a finite time >= 0 s");
  EXPECT_EQ(
      validation_error({{0.0, 0.0, 0.0, false}, {2.0, 0.0, 0.0, false}, {1.0, 0.0, 0.0, false}}),
      "joystick.script[2]: t_s = 1 is before the previous point's 2; times must not "
      "decrease");
  EXPECT_EQ(validation_error({{0.0, 1.5, 0.0, false}}),
            "joystick.script[0]: jx = 1.5; allowed: -1 .. 1");
  EXPECT_EQ(validation_error({{0.0, 0.0, -1.01, false}}),
            "joystick.script[0]: jy = -1.01; allowed: -1 .. 1");
  EXPECT_EQ(validation_error({{0.0, 0.0, NAN, false}}),
            "joystick.script[0]: jy = nan; allowed: -1 .. 1");
}

}  // namespace
}  // namespace contourd::io
