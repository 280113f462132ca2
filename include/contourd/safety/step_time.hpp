#pragma once
// How much of one cycle's step the time since the last MOTION frame allows, where the robot
// follows the reference as a function of time (EGM: each EgmSensor is where the robot should be
// now; the socket module instead executes each step as a move over its own \T, which bounds the
// robot's speed per second by itself, however fast the commands come). The control law
// sizes a step for one period; a sync that comes early (a duplicated, replayed or extra status
// frame or EgmRobot, a glitch on the sync wire) must not move the reference faster per second
// than the period's step does. Each clock, the PC's monotonic clock (the sync's timestamp) and
// the robot's own (its status frames' clock_ms, EGM's header.tm), fills a budget of time; a frame
// may carry the fraction of a step that the smaller budget covers (at most 1), and takes it from
// both. A budget holds at most burst_periods periods, so that the jitter of the syncs' arrival
// costs no speed while over any interval W the reference moves at most (W / period +
// burst_periods - 1) steps: the hard cap and motion.v_max_mm_s hold in time, not per cycle. A
// robot clock that stands or runs back adds nothing; a forged one is bounded by the PC's.
// safety.elapsed_clock: robot uses the robot's clock alone (a simulated robot faster than the
// wall clock); without the robot's syncs, the PC's alone. The first frame of a connection is a
// whole step (the robot stood still before it). Allocation-free: called from the cycle.
#include <cstdint>

#include "contourd/safety/command_limits.hpp"

namespace contourd::safety {

class StepTime {
 public:
  /// What a budget may hold beyond one step: one tenth of a period of arrival jitter.
  static constexpr double burst_periods = 1.1;

  /// `robot_syncs`: the syncs come from the robot, each with its clock (sync.source: robot).
  StepTime(double period_s, ElapsedClock clock, bool robot_syncs);

  /// A new connection: the next frame is a whole step, the clocks start again from it.
  void restart() { started_ = false; }

  /// The fraction (0 to 1) of a period's step a MOTION frame of this sync may carry, taken from
  /// the budgets: `pc_ns` the sync's CLOCK_MONOTONIC time, `robot_clock_ms` the robot's clock
  /// with it (wraps at 2^32 ms).
  double motion_fraction(std::int64_t pc_ns, std::uint32_t robot_clock_ms);

  /// The time the clocks agree has passed since the previous sync, s (the smaller of the two
  /// used; a period at the start of a connection): for the telemetry's speed.
  double last_elapsed_s() const { return last_elapsed_s_; }

 private:
  void advance(std::int64_t pc_ns, std::uint32_t robot_clock_ms);

  double period_s_;
  bool use_pc_clock_;
  bool use_robot_clock_;
  bool started_ = false;
  std::int64_t previous_pc_ns_ = 0;
  std::uint32_t previous_robot_ms_ = 0;
  double pc_budget_s_ = 0.0;
  double robot_budget_s_ = 0.0;
  double last_elapsed_s_ = 0.0;
};

}  // namespace contourd::safety
