#pragma once
// The supervisory control law of one cycle: joystick vectorisation, the three PID
// sub-controllers, motion priority and the vector integration, under one of four control modes
// (paper section 3.1):
//   shared     the operator sets tangential direction and speed, the computer compensates;
//   traded     as shared, but the computer takes authority over tangential motion (stops it)
//              when s falls below traded_take_over_below, and hands it back with hysteresis
//              once s rises above traded_hand_back_above;
//   programmed a preprogrammed direction and speed replace the joystick; the operator's button
//              is a stop (held: no tangential motion);
//   manual     no compensation (setting up): the stick moves the tool in its own x-y plane.
// In the operator-driven modes (shared, traded, manual) tangential motion needs the enabling
// (dead-man) button held. Pure computation: no I/O, no allocation.
//
// Predictive mode (control.prediction): when the predictive model's readings for the moment
// this command executes are given (PredictedReadings, from the prediction room's ToolPredictor),
// each correction is the step's own predicted change whole plus gain x what the commands in
// flight leave (within the PIDs' output limits), the joystick moves in the predicted plate's
// plane, and the motion priority is the product of the
// paper's factor on what the output limits leave of the predicted errors, a factor on the
// measured errors (1 up to measured_free_scale x the paper's limits, 0 at measured_stop_scale x
// them) and the blind horizon's (blind_horizon.hpp: the predictive law's own state). Otherwise
// the paper's law, unchanged; the PIDs run on the measured errors in both, so that falling back
// is bumpless.
#include <cstdint>
#include <optional>

#include "contourd/control/blind_horizon.hpp"
#include "contourd/control/control_output.hpp"
#include "contourd/control/conventions.hpp"
#include "contourd/control/params.hpp"
#include "contourd/control/pid.hpp"
#include "contourd/control/predicted_readings.hpp"

namespace contourd::control {

struct ControlInput {
  double jx = 0.0;  ///< joystick deflection [-1, 1] (before the deadzone)
  double jy = 0.0;
  bool button = false;  ///< enabling button (shared/traded/manual), stop button (programmed)
  double dz_mm = 0.0;   ///< measured extension from mid stroke
  double theta_x_deg = 0.0;
  double theta_y_deg = 0.0;
  /// The predictive mode's readings once this cycle's command executes; the paper's law runs
  /// without them, and unless prediction is enabled.
  std::optional<PredictedReadings> prediction;
};

class ControlLaw {
 public:
  ControlLaw(const AxisGains& gains, const MotionParams& motion, double period_s,
             const PredictionParams& prediction = {});

  ControlOutput step(const ControlInput& in);

  /// New gains take effect next cycle without a bump (Pid::set_params).
  void set_gains(const AxisGains& gains);
  /// New motion parameters; a mode change resets the controllers and hands authority back.
  void set_motion(const MotionParams& motion);
  void set_setpoints(double dz_mm, double theta_x_deg, double theta_y_deg);
  /// Clear controller state and authority (after a fault or a reconnect).
  void reset();

  const MotionParams& motion() const { return motion_; }
  Authority authority() const { return authority_; }

 private:
  Vec3 tangential_velocity(const ControlInput& in, const Mat3& plate) const;
  void update_authority(double s);
  /// The predictive corrections and motion priority (in.prediction given): writes the
  /// corrections.
  double predictive_step(const ControlInput& in, double speed_mm_s, double& ddz, double& dtheta_x,
                         double& dtheta_y);

  MotionParams motion_;
  PredictionParams prediction_;
  double period_s_;
  BlindHorizon horizon_;
  Pid pid_dz_, pid_theta_x_, pid_theta_y_;
  Authority authority_ = Authority::operator_;
  bool authority_changed_ = false;
};

const char* to_string(Authority a);

}  // namespace contourd::control
