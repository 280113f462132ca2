#pragma once
// What the robot can be told to do: every limit that shapes a command frame before it is encoded,
// in one place (the audit point for the robot's motion). The control law proposes a step; this
// turns it into the frame the robot gets:
//   1. translation: |(ddx, ddy, ddz)| is scaled down (direction kept) to at most
//      min(safety.max_step_mm, hard_speed_cap_mm_s * move time);
//   2. rotation: dtheta_x and dtheta_y are each clamped to +-safety.max_rotation_step_deg;
//   3. workspace box: a translation that would take the accumulated motion further outside
//      safety.workspace_*_mm (measured from where the robot stood at connection) is held back;
//      its rotation still goes through;
//   4. the move time is always the cycle period; a frame is MOTION, STOP or neither.
// Frames without MOTION move nothing whatever their values; they carry zeros (and dz).
// Allocation-free, no I/O: called from the cycle.
#include <memory>

#include "contourd/control/control_output.hpp"
#include "contourd/protocol/frames.hpp"
#include "contourd/safety/command_limits.hpp"

namespace contourd::safety {

class WorkspaceBox;

/// What the limiter did to the last motion frame (for telemetry and the log).
struct LimitReport {
  bool step_scaled = false;       ///< the translation was shortened (step or speed limit)
  bool rotation_clamped = false;  ///< a rotation was clamped
  bool workspace_held = false;    ///< the translation was held back at the workspace box
};

class CommandLimiter {
 public:
  /// `move_time_s`: the \T of every move, the cycle period (> 0).
  CommandLimiter(const CommandLimits& limits, double move_time_s);
  ~CommandLimiter();
  CommandLimiter(const CommandLimiter&) = delete;
  CommandLimiter& operator=(const CommandLimiter&) = delete;

  /// The robot (re)connected: it starts from where it stands, the box is measured from there.
  void robot_connected();

  /// A MOTION frame for the control law's step, limited as above (fills last_report()).
  protocol::CommandFrame motion(const control::ControlOutput& step);
  /// A frame that moves nothing (the robot holds; its watchdog stays fed).
  protocol::CommandFrame hold(double dz_mm) const;
  /// A STOP frame (StopMove, ClearPath on the robot).
  protocol::CommandFrame stop(double dz_mm) const;

  const LimitReport& last_report() const { return report_; }
  /// The longest translation a frame may carry, mm.
  /// The robot checks a step in 32-bit floats against its own limits: the limiter stays this
  /// much (relative, about 40 float roundings) inside them, so that a step at the cap passes.
  static constexpr double float_margin = 4e-6;
  double max_translation_mm() const { return max_translation_mm_; }

 private:
  protocol::CommandFrame base_frame(double dz_mm, std::uint32_t flags) const;

  CommandLimits limits_;
  float move_time_s_;
  double max_translation_mm_;
  std::unique_ptr<WorkspaceBox> box_;  // allocated once, at construction
  LimitReport report_;
};

}  // namespace contourd::safety
