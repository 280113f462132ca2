#pragma once
// Parameters of the control law: plain values, filled by the YAML loader (config/) and by tests.
// Units are in the names; gains follow the paper's m = P*e + I*integral(e dt) + D*de/dt where
// m is the correction *per cycle* (mm or deg) and e the error (mm or deg), t in seconds.
#include <cstddef>
#include <cstdint>

#include "contourd/vocabulary/control_mode.hpp"

namespace contourd::control {

enum class AntiWindup : std::uint8_t {
  none,                     ///< only the integral clamp
  conditional_integration,  ///< stop integrating while the output is saturated in the error's sign
  back_calculation,         ///< bleed the integral by the saturation excess / tracking time
};

/// One incremental PID sub-controller (dz, theta_x or theta_y). Units: error unit U = mm or deg.
struct PidParams {
  double P = 0.0;                    ///< [U/cycle per U]
  double I = 0.0;                    ///< [U/cycle per U*s]
  double D = 0.0;                    ///< [U/cycle per U/s]
  double setpoint = 0.0;             ///< [U]
  double derivative_filter_s = 0.0;  ///< first-order filter time constant on de/dt; 0 = unfiltered
  double integral_limit = 0.0;       ///< [U/cycle] bound on |I term|
  double output_limit = 0.0;         ///< [U/cycle] bound on |m|
  AntiWindup anti_windup = AntiWindup::conditional_integration;
  double tracking_time_s = 1.0;  ///< back-calculation time constant
  bool operator==(const PidParams&) const = default;
};

struct AxisGains {
  PidParams dz;       ///< U = mm
  PidParams theta_x;  ///< U = deg
  PidParams theta_y;  ///< U = deg
  bool operator==(const AxisGains&) const = default;
};

using vocabulary::Mode;
using vocabulary::to_string;

/// Who decides tangential motion this cycle (traded control hands this over).
enum class Authority : std::uint8_t { operator_, computer };

/// The predictive mode (prediction/tool_predictor.hpp and control/control_law.hpp explain the
/// method).
/// Where the predictive mode's lag comes from.
enum class LagSource : std::uint8_t {
  robot,       ///< measured from the robot's path frames (protocol v1.1) plus servo_lag_s
  configured,  ///< lag_s as configured
};

struct PredictionParams {
  /// The most contacts the surface fit keeps (prediction::SurfaceFit::capacity): max_samples is
  /// 1 to this.
  static constexpr std::size_t max_samples_limit = 64;
  bool enabled = false;
  LagSource lag_source = LagSource::robot;
  double lag_s = 0.75;  ///< configured: from the robot taking a command to the readings showing it
  double servo_lag_s = 0.0;      ///< robot: what the servos add behind the planned path it reports
  double gain = 0.5;             ///< of the error the commands in flight leave, corrected per cycle
  double window_mm = 80.0;       ///< the surface is fitted over at most this much of the path ...
  double window_min_mm = 20.0;   ///< ... and at least this much (as much as it predicts ahead)
  std::size_t max_samples = 16;  ///< over at most this many of the newest contacts
  double cubic_span_mm = 0.0;    ///< a cubic profile once the samples span this much (0: quadratic)
  // The blind horizon (blind_horizon.hpp): how far beyond what the tool has touched it aims.
  double horizon_start_mm = 50.0;     ///< after a reset
  double horizon_min_mm = 10.0;       ///< never less (the tool keeps moving, slowly)
  double horizon_max_mm = 150.0;      ///< never more
  double horizon_growth_mm_s = 10.0;  ///< while the measured errors stay within their free level
  double max_turn_deg = 10.0;  ///< the normal may turn this much over it (fitted or sharpest seen)
  // The measured errors (what the predictions of one lag ago left).
  double measured_free_scale = 1.5;  ///< up to this many times motion.*_max they do not slow
  double measured_stop_scale = 2.3;  ///< at this many times motion.*_max the tool stands still
  // The tool's end stops (from mid stroke / square): a reading within end_stop_margin x the range
  // of one is not a surface sample.
  double tool_stroke_mm = 8.0;
  double tool_joint_range_deg = 12.0;
  double end_stop_margin = 0.15;
  /// A curvature changing as fast as the fastest change seen leaves the extrapolated normal off by
  /// change x d^2 / 2 after d: the distance ahead is kept to where that stays within this.
  double max_change_error_deg = 6.0;
  bool operator==(const PredictionParams&) const = default;
};

struct MotionParams {
  Mode mode = Mode::shared;
  double v_max_mm_s = 100.0;              ///< maximum surface velocity (full joystick deflection)
  double dz_max_mm = 10.0;                ///< |dz error| at which tangential motion stops (s = 0)
  double theta_x_max_deg = 20.0;          ///< |theta_x error| at which s = 0
  double theta_y_max_deg = 20.0;          ///< |theta_y error| at which s = 0
  double joystick_deadzone = 0.05;        ///< |J| below this counts as zero (normalised deflection)
  double traded_take_over_below = 0.3;    ///< traded: computer takes authority when s < this
  double traded_hand_back_above = 0.7;    ///< traded: hands back once s > this (hysteresis)
  double programmed_direction_deg = 0.0;  ///< programmed: direction in the plate plane, from +x
  double programmed_speed_mm_s = 75.0;    ///< programmed: surface speed
  bool operator==(const MotionParams&) const = default;
};

}  // namespace contourd::control
