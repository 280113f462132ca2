#pragma once
// What the control law proposes for one cycle (ControlLaw::step): the step for the robot and what
// telemetry shows of how it came about. On its own so that the safety room, which limits the step,
// sees the law's output and nothing of the law.
#include "contourd/control/conventions.hpp"
#include "contourd/control/params.hpp"
#include "contourd/control/pid.hpp"

namespace contourd::control {

/// The cycle's output: the 6 values for the robot plus what telemetry shows.
struct ControlOutput {
  double ddx_mm = 0.0, ddy_mm = 0.0, ddz_mm = 0.0;  ///< w, tool frame
  double dz_mm = 0.0;                               ///< measured extension: TCP redefinition
  double dtheta_x_deg = 0.0, dtheta_y_deg = 0.0;    ///< RelTool \Rx then \Ry
  double move_time_s = 0.0;                         ///< t, the \T of the move
  Mode mode = Mode::shared;
  Authority authority = Authority::operator_;
  bool authority_changed = false;  ///< a hand-over happened this cycle
  double s = 0.0;                  ///< motion priority used this cycle
  double speed_mm_s = 0.0;         ///< commanded tangential speed, s * |v|
  Vec3 v_mm_s = Vec3::Zero();      ///< v before the motion priority
  Vec3 u_next = tool_axis();       ///< u' in the current tool frame
  PidTerms pid_dz, pid_theta_x, pid_theta_y;
  bool predicted = false;  ///< the corrections came from the prediction, not the PIDs
};

}  // namespace contourd::control
