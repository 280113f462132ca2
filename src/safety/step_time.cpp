#include "contourd/safety/step_time.hpp"

#include <algorithm>
#include <limits>

namespace contourd::safety {

StepTime::StepTime(double period_s, ElapsedClock clock, bool robot_syncs)
    : period_s_(period_s),
      use_pc_clock_(clock == ElapsedClock::pc_and_robot || !robot_syncs),
      use_robot_clock_(robot_syncs) {}

void StepTime::advance(std::int64_t pc_ns, std::uint32_t robot_clock_ms) {
  const double most_s = burst_periods * period_s_;
  const double pc_s = std::max(static_cast<double>(pc_ns - previous_pc_ns_) * 1e-9, 0.0);
  // Signed difference of a wrapping clock: a repeated or older clock_ms is no time at all.
  const double robot_s = std::max(
      static_cast<double>(static_cast<std::int32_t>(robot_clock_ms - previous_robot_ms_)) * 1e-3,
      0.0);
  pc_budget_s_ = std::min(pc_budget_s_ + pc_s, most_s);
  robot_budget_s_ = std::min(robot_budget_s_ + robot_s, most_s);
  last_elapsed_s_ = std::min(use_pc_clock_ ? pc_s : std::numeric_limits<double>::infinity(),
                             use_robot_clock_ ? robot_s : std::numeric_limits<double>::infinity());
  // Each clock counts from the latest time it has shown: a replayed older value adds nothing,
  // and the robot's next real value adds only the time since that latest one.
  if (pc_ns > previous_pc_ns_) previous_pc_ns_ = pc_ns;
  if (robot_s > 0.0) previous_robot_ms_ = robot_clock_ms;
}

double StepTime::motion_fraction(std::int64_t pc_ns, std::uint32_t robot_clock_ms) {
  if (!started_) {
    started_ = true;
    previous_pc_ns_ = pc_ns;
    previous_robot_ms_ = robot_clock_ms;
    pc_budget_s_ = robot_budget_s_ = 0.0;
    last_elapsed_s_ = period_s_;
    return 1.0;
  }
  advance(pc_ns, robot_clock_ms);
  double budget_s = std::numeric_limits<double>::infinity();
  if (use_pc_clock_) budget_s = pc_budget_s_;
  if (use_robot_clock_) budget_s = std::min(budget_s, robot_budget_s_);
  const double fraction = std::clamp(budget_s / period_s_, 0.0, 1.0);
  pc_budget_s_ = std::max(pc_budget_s_ - fraction * period_s_, 0.0);
  robot_budget_s_ = std::max(robot_budget_s_ - fraction * period_s_, 0.0);
  return fraction;
}

}  // namespace contourd::safety
