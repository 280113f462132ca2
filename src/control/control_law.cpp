#include "contourd/control/control_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "contourd/control/joystick_vector.hpp"
#include "contourd/control/motion_priority.hpp"
#include "contourd/control/vector_integration.hpp"

namespace contourd::control {

ControlLaw::ControlLaw(const AxisGains& gains, const MotionParams& motion, double period_s,
                       const PredictionParams& prediction)
    : motion_(motion),
      prediction_(prediction),
      period_s_(period_s),
      horizon_(prediction),
      pid_dz_(gains.dz),
      pid_theta_x_(gains.theta_x),
      pid_theta_y_(gains.theta_y) {}

void ControlLaw::set_gains(const AxisGains& gains) {
  pid_dz_.set_params(gains.dz);
  pid_theta_x_.set_params(gains.theta_x);
  pid_theta_y_.set_params(gains.theta_y);
}

void ControlLaw::set_motion(const MotionParams& motion) {
  const bool mode_changed = motion.mode != motion_.mode;
  motion_ = motion;
  if (mode_changed) reset();
}

void ControlLaw::set_setpoints(double dz_mm, double theta_x_deg, double theta_y_deg) {
  pid_dz_.set_setpoint(dz_mm);
  pid_theta_x_.set_setpoint(theta_x_deg);
  pid_theta_y_.set_setpoint(theta_y_deg);
}

void ControlLaw::reset() {
  horizon_.reset();
  pid_dz_.reset();
  pid_theta_x_.reset();
  pid_theta_y_.reset();
  authority_ = Authority::operator_;
}

void ControlLaw::update_authority(double s) {
  authority_changed_ = false;
  if (motion_.mode != Mode::traded) {
    authority_changed_ = authority_ != Authority::operator_;
    authority_ = Authority::operator_;
    return;
  }
  if (authority_ == Authority::operator_ && s < motion_.traded_take_over_below) {
    authority_ = Authority::computer;
    authority_changed_ = true;
  } else if (authority_ == Authority::computer && s > motion_.traded_hand_back_above) {
    authority_ = Authority::operator_;
    authority_changed_ = true;
  }
}

Vec3 ControlLaw::tangential_velocity(const ControlInput& in, const Mat3& plate) const {
  // v_max is within the hard speed cap (validated by config; enforced again by the safety room).
  const double v_max = motion_.v_max_mm_s;
  switch (motion_.mode) {
    case Mode::programmed: {
      if (in.button) return Vec3::Zero();  // the operator's stop
      const double phi = deg_to_rad(motion_.programmed_direction_deg);
      const double speed = std::min(motion_.programmed_speed_mm_s, v_max);
      return joystick_vector(std::cos(phi), std::sin(phi), plate, 1.0).v_n * speed;
    }
    case Mode::manual:
      if (!in.button) return Vec3::Zero();
      return joystick_vector(apply_deadzone(in.jx, motion_.joystick_deadzone),
                             apply_deadzone(in.jy, motion_.joystick_deadzone), Mat3::Identity(),
                             v_max)
          .v_mm_s;
    case Mode::shared:
    case Mode::traded:
      if (!in.button) return Vec3::Zero();
      return joystick_vector(apply_deadzone(in.jx, motion_.joystick_deadzone),
                             apply_deadzone(in.jy, motion_.joystick_deadzone), plate, v_max)
          .v_mm_s;
  }
  return Vec3::Zero();
}

ControlOutput ControlLaw::step(const ControlInput& in) {
  ControlOutput cmd;
  cmd.mode = motion_.mode;
  cmd.move_time_s = period_s_;
  cmd.dz_mm = in.dz_mm;

  const bool compensate = motion_.mode != Mode::manual;
  double ddz = 0.0, dtheta_x = 0.0, dtheta_y = 0.0;
  double s = 1.0;
  if (compensate) {
    ddz = pid_dz_.update(in.dz_mm, period_s_);
    dtheta_x = pid_theta_x_.update(in.theta_x_deg, period_s_);
    dtheta_y = pid_theta_y_.update(in.theta_y_deg, period_s_);
    const bool readings_finite =
        std::isfinite(in.dz_mm) && std::isfinite(in.theta_x_deg) && std::isfinite(in.theta_y_deg);
    // An unusable reading says nothing about the surface: no tangential motion (s = 0).
    s = readings_finite ? motion_priority(pid_dz_.terms().error, pid_theta_x_.terms().error,
                                          pid_theta_y_.terms().error, motion_.dz_max_mm,
                                          motion_.theta_x_max_deg, motion_.theta_y_max_deg)
                        : 0.0;
    cmd.predicted = readings_finite && prediction_.enabled && in.prediction.has_value();
    cmd.pid_dz = pid_dz_.terms();
    cmd.pid_theta_x = pid_theta_x_.terms();
    cmd.pid_theta_y = pid_theta_y_.terms();
  }

  // Manual mode has no plate information to follow: it moves in the tool's own x-y plane.
  // Predictive: the plate as it will stand when this command executes.
  const Mat3 plate = !compensate ? Mat3::Identity()
                     : cmd.predicted
                         ? plate_orientation(in.prediction->theta_x_deg, in.prediction->theta_y_deg)
                         : plate_orientation(in.theta_x_deg, in.theta_y_deg);
  Vec3 v = tangential_velocity(in, plate);
  if (cmd.predicted) s = predictive_step(in, v.norm(), ddz, dtheta_x, dtheta_y);
  update_authority(s);
  if (authority_ == Authority::computer || !v.allFinite()) v = Vec3::Zero();

  const MotionStep step = integrate_vectors(tool_axis(), ddz, v, s, period_s_, dtheta_x, dtheta_y);
  cmd.ddx_mm = step.w_mm.x();
  cmd.ddy_mm = step.w_mm.y();
  cmd.ddz_mm = step.w_mm.z();
  cmd.dtheta_x_deg = dtheta_x;
  cmd.dtheta_y_deg = dtheta_y;
  cmd.u_next = step.u_next;
  cmd.s = s;
  cmd.v_mm_s = v;
  cmd.speed_mm_s = s * v.norm();
  cmd.authority = authority_;
  cmd.authority_changed = authority_changed_;
  return cmd;
}

double ControlLaw::predictive_step(const ControlInput& in, double speed_mm_s, double& ddz,
                                   double& dtheta_x, double& dtheta_y) {
  const PredictedReadings& p = *in.prediction;
  const PredictionParams& pp = prediction_;
  // The step's own change is corrected whole (it comes from the fit's shape, smooth); the error
  // the commands in flight leave (it moves with every new sample) by the gain: a filter on the
  // fit's noise that does not lag behind the surface's curvature.
  const auto wanted = [&pp](double error_after_step, double error_at_end) {
    return error_after_step - (1.0 - pp.gain) * error_at_end;
  };
  const auto limited = [](double correction, const Pid& pid) {
    const double limit = pid.params().output_limit;
    return std::clamp(correction, -limit, limit);
  };
  const double sp_dz = pid_dz_.params().setpoint;
  const double sp_x = pid_theta_x_.params().setpoint;
  const double sp_y = pid_theta_y_.params().setpoint;
  const double e_dz = p.dz_mm - sp_dz;
  const double e_x = p.theta_x_deg - sp_x;
  const double e_y = p.theta_y_deg - sp_y;
  const double want_dz = wanted(e_dz, p.dz_end_mm - sp_dz);
  const double want_x = wanted(e_x, p.theta_x_end_deg - sp_x);
  const double want_y = wanted(e_y, p.theta_y_end_deg - sp_y);
  ddz = limited(want_dz, pid_dz_);
  dtheta_x = limited(want_x, pid_theta_x_);
  dtheta_y = limited(want_y, pid_theta_y_);

  // 1. What the output limits keep this command from correcting.
  const double s_predicted =
      motion_priority(want_dz - ddz, want_x - dtheta_x, want_y - dtheta_y, motion_.dz_max_mm,
                      motion_.theta_x_max_deg, motion_.theta_y_max_deg);
  // 2. The measured errors are what the predictions of one lag ago left: up to free_scale x the
  //    paper's limits they are the tool working inside its compliance; beyond, the tool slows,
  //    to standing still at stop_scale x them.
  const auto measured = [&pp](double error, double max) {
    if (!std::isfinite(error) || !(max > 0.0)) return 0.0;
    const double free = pp.measured_free_scale * max, stop = pp.measured_stop_scale * max;
    return std::clamp((stop - std::abs(error)) / (stop - free), 0.0, 1.0);
  };
  const double m_dz = pid_dz_.terms().error, m_x = pid_theta_x_.terms().error,
               m_y = pid_theta_y_.terms().error;
  const double s_measured = measured(m_dz, motion_.dz_max_mm) *
                            measured(m_x, motion_.theta_x_max_deg) *
                            measured(m_y, motion_.theta_y_max_deg);
  // 3. The blind horizon, learned from those same errors (blind_horizon.hpp): the speed at which
  //    the command executes no further beyond the newest contact than it allows.
  const double free = pp.measured_free_scale;
  const double ratio = std::max({std::abs(m_dz) / (free * motion_.dz_max_mm),
                                 std::abs(m_x) / (free * motion_.theta_x_max_deg),
                                 std::abs(m_y) / (free * motion_.theta_y_max_deg)});
  HorizonInput h;
  h.error_ratio = ratio;
  h.ahead_mm = p.ahead_mm;
  h.turn_deg_per_mm = rad_to_deg(p.curvature_per_mm);
  h.seen_deg_per_mm = rad_to_deg(p.curvature_seen_per_mm);
  h.lag_s = p.lag_s;
  const double allowed_mm = horizon_.update(h, period_s_);
  const double blind_mm = speed_mm_s * (p.lag_s + period_s_);
  const double s_horizon = blind_mm > allowed_mm ? allowed_mm / blind_mm : 1.0;
  // 4. A curvature changing as fast as the fastest change seen lately leaves the extrapolated
  //    normal change d^2 / 2 off after d: the distance in flight within max_change_error_deg
  //    (a factor of its own: where both this and the horizon bind, both slow).
  const double change = rad_to_deg(p.curvature_change_per_mm2);
  const double change_mm =
      change > 0.0 ? std::max(pp.horizon_min_mm, std::sqrt(2.0 * pp.max_change_error_deg / change))
                   : std::numeric_limits<double>::infinity();
  const double s_change = blind_mm > change_mm ? change_mm / blind_mm : 1.0;
  return s_predicted * s_horizon * s_measured * s_change;
}

const char* to_string(Authority a) { return a == Authority::computer ? "computer" : "operator"; }

}  // namespace contourd::control
