// StepTime: the step a MOTION frame may carry in proportion to the time since the last one, on
// the stricter of the PC's clock and the robot's; each case's figures follow from the period.
#include "contourd/safety/step_time.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace contourd::safety {
namespace {

constexpr double period_s = 0.020;
constexpr std::int64_t ms = 1'000'000;  // ns

// The distance in steps that syncs at these PC times (ms) and robot clocks (ms) may move.
double steps_for(StepTime& t, std::initializer_list<std::pair<double, std::uint32_t>> syncs) {
  double steps = 0.0;
  for (const auto& [pc_ms, robot_ms] : syncs) {
    steps += t.motion_fraction(static_cast<std::int64_t>(pc_ms * ms), robot_ms);
  }
  return steps;
}

TEST(StepTime, ARegularSyncMovesAWholeStepEachPeriod) {
  StepTime t(period_s, ElapsedClock::pc_and_robot, true);
  EXPECT_DOUBLE_EQ(steps_for(t, {{0, 1000}, {20, 1020}, {40, 1040}, {60, 1060}}), 4.0);
}

TEST(StepTime, DuplicatedSyncsShareThePeriod) {
  // Every robot datagram twice, 10 ms apart on the PC: the copy carries the robot's clock again.
  StepTime t(period_s, ElapsedClock::pc_and_robot, true);
  const double steps = steps_for(t, {{0, 1000},
                                     {10, 1000},
                                     {20, 1020},
                                     {30, 1020},
                                     {40, 1040},
                                     {50, 1040},
                                     {60, 1060},
                                     {70, 1060}});
  // 70 ms after the first: 3.5 periods plus the first whole step, not 8 steps.
  EXPECT_LE(steps, 1.0 + 70.0 / 20.0 + 1e-9);
  EXPECT_GE(steps, 4.0 - 1e-9);
}

TEST(StepTime, ExtraSyncsWithAForgedRobotClockAreBoundByThePcsClock) {
  // A sender that advances the robot's clock by a period in each of its datagrams, 5 ms apart.
  StepTime t(period_s, ElapsedClock::pc_and_robot, true);
  double steps = 0.0;
  for (int i = 0; i <= 100; ++i) {
    steps += t.motion_fraction(static_cast<std::int64_t>(i) * 5 * ms,
                               static_cast<std::uint32_t>(1000 + 20 * i));
  }
  // 500 ms: 25 periods, the first whole step, and at most the budget's burst beyond.
  EXPECT_LE(steps, 1.0 + 25.0 + StepTime::burst_periods - 1.0 + 1e-9);
  EXPECT_GE(steps, 25.0);
}

TEST(StepTime, AReplayedOlderRobotClockMovesNothing) {
  StepTime t(period_s, ElapsedClock::pc_and_robot, true);
  steps_for(t, {{0, 5000}, {20, 5020}});
  EXPECT_DOUBLE_EQ(t.motion_fraction(30 * ms, 4000), 0.0) << "a replay from a second ago";
  // The robot's next real datagram moves only what the time since its previous one allows.
  EXPECT_DOUBLE_EQ(t.motion_fraction(40 * ms, 5040), 1.0);
  EXPECT_DOUBLE_EQ(t.motion_fraction(41 * ms, 4000), 0.0);
  EXPECT_NEAR(t.motion_fraction(60 * ms, 5060), 1.0, 1e-9);
}

TEST(StepTime, JitterOfTheArrivalCostsNoSpeed) {
  // The PC sees the robot's 20 ms datagrams 1 ms early and 1 ms late by turns.
  StepTime t(period_s, ElapsedClock::pc_and_robot, true);
  double steps = t.motion_fraction(0, 0);
  for (int i = 1; i <= 100; ++i) {
    const double pc_ms = 20.0 * i + (i % 2 == 0 ? 1.0 : -1.0);
    steps += t.motion_fraction(static_cast<std::int64_t>(pc_ms * ms),
                               static_cast<std::uint32_t>(20 * i));
  }
  EXPECT_NEAR(steps, 101.0, 0.1);
}

TEST(StepTime, ALateSyncIsNotMadeUpFor) {
  StepTime t(period_s, ElapsedClock::pc_and_robot, true);
  // 100 ms of silence, then syncs come fast: the budget holds at most burst_periods.
  const double steps = steps_for(t, {{0, 0}, {100, 100}, {101, 101}, {102, 102}});
  EXPECT_NEAR(steps, 1.0 + StepTime::burst_periods + 2.0 / 20.0, 1e-9);
}

TEST(StepTime, TheRobotsClockAloneForASimulatedRobot) {
  // Lockstep: the PC sees the robot's 20 ms periods 1 ms apart; its clock is not the robot's.
  StepTime t(period_s, ElapsedClock::robot, true);
  EXPECT_DOUBLE_EQ(steps_for(t, {{0, 0}, {1, 20}, {2, 40}, {3, 40}}), 3.0);
}

TEST(StepTime, WithoutTheRobotsSyncsThePcsClockAlone) {
  // A GPIO or timer sync: the robot's clock_ms may not have moved by the edge.
  StepTime t(period_s, ElapsedClock::pc_and_robot, false);
  EXPECT_DOUBLE_EQ(steps_for(t, {{0, 7}, {20, 7}, {40, 7}}), 3.0);
  EXPECT_DOUBLE_EQ(t.motion_fraction(45 * ms, 7), 0.25) << "a glitch 5 ms after the edge";
}

TEST(StepTime, ANewConnectionStartsWithAWholeStep) {
  StepTime t(period_s, ElapsedClock::pc_and_robot, true);
  steps_for(t, {{0, 100}, {20, 120}});
  t.restart();
  EXPECT_DOUBLE_EQ(t.motion_fraction(21 * ms, 7), 1.0) << "another robot clock, just after";
  EXPECT_DOUBLE_EQ(t.motion_fraction(21 * ms, 7), 0.0);
}

}  // namespace
}  // namespace contourd::safety
