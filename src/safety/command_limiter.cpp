#include "contourd/safety/command_limiter.hpp"

#include <algorithm>
#include <cmath>

#include "workspace_box.hpp"

namespace contourd::safety {

CommandLimiter::CommandLimiter(const CommandLimits& limits, double move_time_s)
    : limits_(limits),
      move_time_s_(static_cast<float>(move_time_s)),
      max_translation_mm_(
          std::min(limits.max_step_mm, hard_speed_cap_mm_s * static_cast<double>(move_time_s_)) *
          (1.0 - float_margin)),
      box_(std::make_unique<WorkspaceBox>(limits)) {}

CommandLimiter::~CommandLimiter() = default;

void CommandLimiter::robot_connected() { box_->reset(); }

protocol::CommandFrame CommandLimiter::base_frame(double dz_mm, std::uint32_t flags) const {
  protocol::CommandFrame f{};
  f.dz_mm = static_cast<float>(dz_mm);
  f.move_time_s = move_time_s_;
  f.flags = flags;
  return f;
}

protocol::CommandFrame CommandLimiter::hold(double dz_mm) const { return base_frame(dz_mm, 0u); }

protocol::CommandFrame CommandLimiter::stop(double dz_mm) const {
  return base_frame(dz_mm, protocol::flag_stop);
}

protocol::CommandFrame CommandLimiter::motion(const control::ControlOutput& step) {
  report_ = LimitReport{};
  protocol::CommandFrame f = base_frame(step.dz_mm, protocol::flag_motion);

  // 1. Translation: shorten, never turn.
  double k = 1.0;
  const double length =
      std::sqrt(step.ddx_mm * step.ddx_mm + step.ddy_mm * step.ddy_mm + step.ddz_mm * step.ddz_mm);
  if (length > max_translation_mm_) {
    k = max_translation_mm_ / length;
    report_.step_scaled = true;
  }
  f.ddx_mm = static_cast<float>(step.ddx_mm * k);
  f.ddy_mm = static_cast<float>(step.ddy_mm * k);
  f.ddz_mm = static_cast<float>(step.ddz_mm * k);

  // 2. Rotation, per axis.
  const double rot = limits_.max_rotation_step_deg;
  const double rx = std::clamp(step.dtheta_x_deg, -rot, rot);
  const double ry = std::clamp(step.dtheta_y_deg, -rot, rot);
  report_.rotation_clamped = rx != step.dtheta_x_deg || ry != step.dtheta_y_deg;
  f.dtheta_x_deg = static_cast<float>(rx);
  f.dtheta_y_deg = static_cast<float>(ry);

  // 3. The workspace box, on the values the robot will really get.
  report_.workspace_held = !box_->admit(f);
  return f;
}

}  // namespace contourd::safety
