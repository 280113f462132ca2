// util::Result: a value or one error, Status for "done or why not", the upcast a device factory
// needs, an error payload of its own, and the programming error of reading a missing value.
#include "contourd/util/result.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

namespace contourd::util {
namespace {

struct Device {
  virtual ~Device() = default;
  virtual int id() const = 0;
};

struct Stick final : Device {
  explicit Stick(int n) : n(n) {}
  int id() const override { return n; }
  int n;
};

Result<std::unique_ptr<Stick>> open_stick(int n) {
  if (n < 0) return fail("joystick.axis_x = " + std::to_string(n) + "; allowed: 0 .. 255");
  return std::make_unique<Stick>(n);
}

TEST(Result, HoldsTheValueItWasGiven) {
  Result<int> r = 7;
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value(), 7);
  EXPECT_EQ(r.error(), "") << "no error to tell";
  r.value() = 8;
  EXPECT_EQ(std::as_const(r).value(), 8);
}

TEST(Result, HoldsTheErrorItWasGiven) {
  const Result<int> r = fail("sensors.device: no IIO device 0");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "sensors.device: no IIO device 0");
}

TEST(Result, AStringValueIsNotTakenForAnError) {
  const Result<std::string> value = std::string("0123456789abcdef");
  const Result<std::string> error = fail("hmi.token_file: cannot read");
  ASSERT_TRUE(value.ok());
  EXPECT_EQ(value.value(), "0123456789abcdef");
  ASSERT_FALSE(error.ok());
  EXPECT_EQ(error.error(), "hmi.token_file: cannot read");
}

TEST(Result, TakesAMoveOnlyValueOut) {
  Result<std::unique_ptr<Stick>> r = open_stick(3);
  ASSERT_TRUE(r.ok());
  const std::unique_ptr<Stick> stick = r.take();
  ASSERT_NE(stick, nullptr);
  EXPECT_EQ(stick->id(), 3);
}

TEST(Result, HandsADerivedDeviceOnAsItsInterface) {
  Result<std::unique_ptr<Device>> opened = open_stick(4);
  ASSERT_TRUE(opened.ok());
  EXPECT_EQ(opened.value()->id(), 4);

  Result<std::unique_ptr<Device>> refused = open_stick(-1);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error(), "joystick.axis_x = -1; allowed: 0 .. 255");

  static_assert(
      std::is_constructible_v<Result<std::unique_ptr<Device>>, Result<std::unique_ptr<Stick>>&&>);
  static_assert(
      !std::is_constructible_v<Result<std::unique_ptr<Stick>>, Result<std::unique_ptr<Device>>&&>,
      "no downcast");
  static_assert(!std::is_constructible_v<Result<int>, Result<std::string>&&>,
                "no conversion between unrelated values");
}

TEST(Result, HoldsAnOptionalValueAndItsAbsence) {
  const Result<std::optional<int>> none = std::optional<int>();
  const Result<std::optional<int>> some = std::optional<int>(5);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none.value().has_value());
  ASSERT_TRUE(some.ok());
  EXPECT_EQ(some.value(), 5);
}

struct ExitError {
  std::string message;
  bool bad_input = false;
};

TEST(Result, CarriesAnErrorOfItsOwnType) {
  const Result<int, ExitError> bad = fail(ExitError{"t.mod:3:7: unexpected THEN", true});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "t.mod:3:7: unexpected THEN");
  EXPECT_TRUE(bad.error().bad_input);

  const Result<int, ExitError> good = 1;
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(good.error().message, "");
  EXPECT_FALSE(good.error().bad_input);

  Result<std::unique_ptr<Device>, ExitError> upcast =
      Result<std::unique_ptr<Stick>, ExitError>(fail(ExitError{"no stick", false}));
  ASSERT_FALSE(upcast.ok());
  EXPECT_EQ(upcast.error().message, "no stick");
}

Status check_period(double period_s) {
  if (period_s > 0.0) return {};
  return fail("cycle.period_s: " + std::to_string(period_s) + "; allowed: more than 0 s");
}

TEST(Status, IsDoneOrSaysWhyNot) {
  const Status done = check_period(0.15);
  EXPECT_TRUE(done.ok());
  EXPECT_EQ(done.error(), "");
  const Status refused = check_period(0.0);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error(), "cycle.period_s: 0.000000; allowed: more than 0 s");
  Status later = done;
  later = refused;
  EXPECT_FALSE(later.ok());
  EXPECT_EQ(later.error(), refused.error());
}

using ResultDeathTest = ::testing::Test;

TEST_F(ResultDeathTest, ReadingTheValueOfAFailureAbortsWithItsError) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  Result<std::unique_ptr<Stick>> refused = open_stick(-2);
  EXPECT_DEATH((void)refused.value(),
               "the value of a failed result was read: joystick.axis_x = -2; allowed: 0 .. 255");
  EXPECT_DEATH((void)refused.take(), "the value of a failed result was read");
  const Result<int, ExitError> other = fail(ExitError{"t.mod:1:1: x", true});
  EXPECT_DEATH((void)other.value(), "the value of a failed result was read");
}

}  // namespace
}  // namespace contourd::util
