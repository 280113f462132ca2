#pragma once
// Parameters of the virtual cell, from two files in config/:
//   <preset>.yaml       the robot controller's timing (cycle, look-ahead, servo lag, move time
//                       variability, the robot interface) and the lockstep clock's timing; what
//                       the RAPID program decides itself (watchdog, per-cycle limits) is the
//                       module's CONSTs, not a preset's;
//   tool.yaml           the compliant tool, its potentiometers and ADC, and the physics settings.
// Both are validated completely before use, with file:line:column messages; every key is required
// (the files document each value), so the structs below carry no defaults of their own.
#include <cstdint>
#include <string>

#include "contourd/util/result.hpp"

namespace contourd::cell {

enum class ServoLagModel : std::uint8_t { first_order, delay };

struct ServoLag {
  ServoLagModel model = ServoLagModel::first_order;
  double time_s = 0.0;  ///< first-order time constant, or pure delay
};

/// How the PC commands the robot: the RAPID socket program (rapid/ContourServer.mod, time-specified
/// moves of 20 ms and more), or Externally Guided Motion (a 4 ms robot-clocked path).
enum class RobotInterface : std::uint8_t { socket, egm };

struct RobotTiming {
  RobotInterface interface = RobotInterface::socket;
  double cycle_s = 0.0;     ///< nominal cycle: the daemon's cycle.period_s and move time
  int lookahead_moves = 0;  ///< moves the program pointer may run ahead of the robot
  ServoLag servo_lag;
  double move_time_jitter_s = 0.0;  ///< a move takes its \T plus 0 to this (seeded)
};

/// How the lockstep clock places the daemon's actions in simulated time.
struct LockstepTiming {
  double sensor_read_s = 0.0;      ///< after a sync, when the daemon reads the sensors
  double command_arrival_s = 0.0;  ///< after a sync, when its command reaches the robot
  double wall_timeout_s = 0.0;     ///< real time to wait for a command before the watchdog
};

struct CellPreset {
  std::string source_path;
  RobotTiming robot;
  LockstepTiming lockstep;
};

struct ToolParams {
  double l_mid_mm = 0.0;            ///< flange to plate pivot at mid stroke: the TCP's L_mid
  double stroke_mm = 0.0;           ///< the shaft travels +-stroke from mid
  double force_N = 0.0;             ///< constant pneumatic force pushing the shaft out
  double angle_range_deg = 0.0;     ///< each plate joint turns +-range
  double plate_length_mm = 0.0;     ///< along tool x
  double plate_width_mm = 0.0;      ///< along tool y
  double plate_thickness_mm = 0.0;  ///< pivot to contact face
  double moving_mass_kg = 0.0;      ///< shaft and joint housing
  double plate_mass_kg = 0.0;
  double slide_damping_N_s_per_m = 0.0;
  double hinge_stiffness_Nm_per_rad = 0.0;
  double hinge_damping_Nm_s_per_rad = 0.0;
  double friction = 0.0;  ///< sliding friction coefficient plate-surface
  /// The robot's motion supervision stops it when the shaft's force on the flange, low-pass
  /// filtered with collision_filter_s, exceeds this (the tool driven into its end stop).
  double collision_force_N = 0.0;
  double collision_filter_s = 0.0;
};

struct AdcChannelParams {
  unsigned index = 0;        ///< K of in_voltageK_raw
  double mid_mV = 0.0;       ///< output at joint position 0
  double mV_per_unit = 0.0;  ///< per mm (dz) or per deg (angles); negative: wired reversed
};

struct SensorParams {
  int adc_bits = 0;
  double vref_mV = 0.0;
  double noise_counts_rms = 0.0;  ///< Gaussian noise before quantisation
  double update_period_s = 0.0;   ///< real-time clock: how often the files are rewritten
  AdcChannelParams dz, theta_x, theta_y;
  double scale_mV() const;  ///< mV per count: vref / 2^bits
  int max_count() const { return (1 << adc_bits) - 1; }
};

struct PhysicsParams {
  double timestep_s = 0.0;
  double settle_s = 0.0;                 ///< simulated before the robot accepts a client
  double hfield_spacing_mm = 0.0;        ///< sampling of sine/profile surfaces along x
  double contact_time_constant_s = 0.0;  ///< MuJoCo solref time constant of the plate's contacts
  double limit_time_constant_s = 0.0;    ///< ... of the joints' end stops
};

struct ToolModel {
  std::string source_path;
  ToolParams tool;
  SensorParams sensors;
  PhysicsParams physics;
};

/// The file's parameters, or every error found, one "file:line:column: key: message" per line.
util::Result<CellPreset> load_preset(const std::string& path);
util::Result<ToolModel> load_tool_model(const std::string& path);

}  // namespace contourd::cell
