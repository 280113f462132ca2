#include "contourd/cell/sim/cell_params.hpp"

#include <array>
#include <cmath>

#include "contourd/yaml/document.hpp"
#include "contourd/yaml/map_reader.hpp"

namespace contourd::cell {
namespace {

using yaml::above;
using yaml::at_least;
using yaml::between;
using yaml::Choice;
using yaml::MapReader;
using yaml::Need;

constexpr std::array<Choice<RobotInterface>, 2> interfaces{{
    {"socket", RobotInterface::socket},
    {"egm", RobotInterface::egm},
}};
constexpr std::array<Choice<ServoLagModel>, 2> servo_models{{
    {"first_order", ServoLagModel::first_order},
    {"delay", ServoLagModel::delay},
}};

/// Reads a required number into `out`; false when missing or invalid (already reported).
bool read(MapReader& m, std::string_view key, double& out, const yaml::Range& range) {
  return m.number(key, out, Need::required, range).valid;
}

template <class T>
bool read(MapReader& m, std::string_view key, T& out, long long lo, long long hi) {
  return m.integer(key, out, Need::required, lo, hi).valid;
}

bool read_robot(MapReader& root, RobotTiming& r) {
  MapReader m = root.child("robot", Need::required);
  bool ok = m.present();
  ok &= m.choice("interface", r.interface, Need::required, interfaces).valid;
  ok &= read(m, "cycle_s", r.cycle_s, between(0.002, 1.0, "s"));
  ok &= read(m, "lookahead_moves", r.lookahead_moves, 1, 8);
  ok &= read(m, "move_time_jitter_s", r.move_time_jitter_s, between(0.0, 0.1, "s"));
  MapReader lag = m.child("servo_lag", Need::required);
  const bool model_ok = lag.choice("model", r.servo_lag.model, Need::required, servo_models).valid;
  ok &= lag.present() && model_ok;
  ok &= read(lag, "time_s", r.servo_lag.time_s, between(0.0, 1.0, "s"));
  lag.finish();
  m.finish();
  return ok;
}

bool read_lockstep(MapReader& root, LockstepTiming& l, double cycle_s) {
  MapReader m = root.child("lockstep", Need::required);
  bool ok = m.present();
  ok &= read(m, "sensor_read_s", l.sensor_read_s, at_least(0, "s"));
  ok &= read(m, "command_arrival_s", l.command_arrival_s, above(0, "s"));
  ok &= read(m, "wall_timeout_s", l.wall_timeout_s, between(0.01, 600, "s"));
  if (ok && l.command_arrival_s <= l.sensor_read_s) {
    m.diagnostics().add(m.mark_of("command_arrival_s"), m.path_of("command_arrival_s"),
                        "must be more than sensor_read_s (" + yaml::format_number(l.sensor_read_s) +
                            " s): the daemon sends after it has read the sensors");
    ok = false;
  }
  if (ok && cycle_s > 0 && l.command_arrival_s >= cycle_s) {
    m.diagnostics().add(m.mark_of("command_arrival_s"), m.path_of("command_arrival_s"),
                        "must be less than robot.cycle_s (" + yaml::format_number(cycle_s) + " s)");
    ok = false;
  }
  m.finish();
  return ok;
}

bool read_tool(MapReader& root, ToolParams& t) {
  MapReader m = root.child("tool", Need::required);
  bool ok = m.present();
  ok &= read(m, "l_mid_mm", t.l_mid_mm, between(10, 2000, "mm"));
  ok &= read(m, "stroke_mm", t.stroke_mm, between(0.5, 100, "mm"));
  ok &= read(m, "force_N", t.force_N, between(0.1, 1000, "N"));
  ok &= read(m, "angle_range_deg", t.angle_range_deg, between(0.5, 60, "deg"));
  ok &= read(m, "plate_length_mm", t.plate_length_mm, between(5, 500, "mm"));
  ok &= read(m, "plate_width_mm", t.plate_width_mm, between(5, 500, "mm"));
  ok &= read(m, "plate_thickness_mm", t.plate_thickness_mm, between(1, 50, "mm"));
  ok &= read(m, "moving_mass_kg", t.moving_mass_kg, between(0.001, 20, "kg"));
  ok &= read(m, "plate_mass_kg", t.plate_mass_kg, between(0.001, 20, "kg"));
  ok &= read(m, "slide_damping_N_s_per_m", t.slide_damping_N_s_per_m, at_least(0, "N s/m"));
  ok &= read(m, "hinge_stiffness_Nm_per_rad", t.hinge_stiffness_Nm_per_rad, at_least(0, "N m/rad"));
  ok &=
      read(m, "hinge_damping_Nm_s_per_rad", t.hinge_damping_Nm_s_per_rad, at_least(0, "N m s/rad"));
  ok &= read(m, "friction", t.friction, between(0, 2));
  ok &= read(m, "collision_force_N", t.collision_force_N, above(0, "N"));
  ok &= read(m, "collision_filter_s", t.collision_filter_s, between(0, 1, "s"));
  if (ok && t.collision_force_N <= 2.0 * t.force_N) {
    m.diagnostics().add(m.mark_of("collision_force_N"), m.path_of("collision_force_N"),
                        "must be more than twice force_N (" + yaml::format_number(t.force_N) +
                            " N): the plate's normal contact force would trip it");
    ok = false;
  }
  m.finish();
  return ok;
}

bool read_channel(MapReader& parent, std::string_view key, AdcChannelParams& c) {
  MapReader m = parent.child(key, Need::required);
  bool ok = m.present();
  ok &= read(m, "index", c.index, 0, 255);
  ok &= read(m, "mid_mV", c.mid_mV, at_least(0, "mV"));
  ok &= read(m, "mV_per_unit", c.mV_per_unit, yaml::any_finite("mV"));
  if (ok && c.mV_per_unit == 0.0) {
    m.diagnostics().add(m.mark_of("mV_per_unit"), m.path_of("mV_per_unit"),
                        "must not be 0 (the channel would not measure anything)");
    ok = false;
  }
  m.finish();
  return ok;
}

/// The channel's output over the joint's whole range must stay inside the ADC input.
bool check_span(MapReader& m, std::string_view key, const AdcChannelParams& c, double range,
                double vref_mV, const char* unit) {
  const double lo = c.mid_mV - std::abs(c.mV_per_unit) * range;
  const double hi = c.mid_mV + std::abs(c.mV_per_unit) * range;
  if (lo >= 0.0 && hi <= vref_mV) return true;
  m.diagnostics().add(m.mark_of(key), m.path_of(key),
                      "over the joint range +-" + yaml::format_number(range) + " " + unit +
                          " the output spans " + yaml::format_number(lo) + " to " +
                          yaml::format_number(hi) + " mV, outside the ADC input 0 to " +
                          yaml::format_number(vref_mV) + " mV");
  return false;
}

bool read_sensors(MapReader& root, SensorParams& s, const ToolParams& tool, bool tool_ok) {
  MapReader m = root.child("sensors", Need::required);
  bool ok = m.present();
  ok &= read(m, "adc_bits", s.adc_bits, 8, 24);
  ok &= read(m, "vref_mV", s.vref_mV, above(0, "mV"));
  ok &= read(m, "noise_counts_rms", s.noise_counts_rms, between(0, 100, "counts"));
  ok &= read(m, "update_period_s", s.update_period_s, between(0.0005, 1, "s"));
  MapReader ch = m.child("channels", Need::required);
  ok &= ch.present();
  ok &= read_channel(ch, "dz", s.dz);
  ok &= read_channel(ch, "theta_x", s.theta_x);
  ok &= read_channel(ch, "theta_y", s.theta_y);
  if (ok && (s.dz.index == s.theta_x.index || s.dz.index == s.theta_y.index ||
             s.theta_x.index == s.theta_y.index)) {
    m.diagnostics().add(ch.self().mark, ch.path_of("index"),
                        "dz, theta_x and theta_y need three different channel indices");
    ok = false;
  }
  if (ok && tool_ok) {
    ok &= check_span(ch, "dz", s.dz, tool.stroke_mm, s.vref_mV, "mm");
    ok &= check_span(ch, "theta_x", s.theta_x, tool.angle_range_deg, s.vref_mV, "deg");
    ok &= check_span(ch, "theta_y", s.theta_y, tool.angle_range_deg, s.vref_mV, "deg");
  }
  ch.finish();
  m.finish();
  return ok;
}

bool read_physics(MapReader& root, PhysicsParams& p) {
  MapReader m = root.child("physics", Need::required);
  bool ok = m.present();
  ok &= read(m, "timestep_s", p.timestep_s, between(0.0001, 0.002, "s"));
  ok &= read(m, "settle_s", p.settle_s, between(0, 10, "s"));
  ok &= read(m, "hfield_spacing_mm", p.hfield_spacing_mm, between(0.5, 50, "mm"));
  ok &= read(m, "contact_time_constant_s", p.contact_time_constant_s, between(0.0002, 0.1, "s"));
  ok &= read(m, "limit_time_constant_s", p.limit_time_constant_s, between(0.0002, 0.1, "s"));
  for (const auto& [key, value] : {std::pair{"contact_time_constant_s", p.contact_time_constant_s},
                                   std::pair{"limit_time_constant_s", p.limit_time_constant_s}}) {
    if (ok && value < 2.0 * p.timestep_s) {
      m.diagnostics().add(m.mark_of(key), m.path_of(key),
                          "must be at least twice timestep_s (" +
                              yaml::format_number(p.timestep_s) +
                              " s), or MuJoCo's constraints become unstable");
      ok = false;
    }
  }
  m.finish();
  return ok;
}

/// `contents` names the file's sections for the message when the top level is not a map.
template <class T, class ReadAll>
util::Result<T> load(const std::string& path, std::string_view contents, ReadAll read_all) {
  yaml::Diagnostics diag(path);
  if (const auto doc = yaml::load_map_file(path, diag, contents)) {
    MapReader root = MapReader::root(*doc, diag);
    T params;
    params.source_path = path;
    const bool ok = read_all(root, params);
    root.finish();
    if (ok && diag.empty()) return params;
  }
  return util::fail(yaml::format_errors(diag.take_sorted()));
}

}  // namespace

double SensorParams::scale_mV() const { return vref_mV / static_cast<double>(1 << adc_bits); }

util::Result<CellPreset> load_preset(const std::string& path) {
  constexpr std::string_view contents = "sections (robot, lockstep)";
  return load<CellPreset>(path, contents, [](MapReader& root, CellPreset& p) {
    const bool robot_ok = read_robot(root, p.robot);
    const bool lockstep_ok = read_lockstep(root, p.lockstep, robot_ok ? p.robot.cycle_s : 0.0);
    return robot_ok && lockstep_ok;
  });
}

util::Result<ToolModel> load_tool_model(const std::string& path) {
  constexpr std::string_view contents = "sections (tool, sensors, physics)";
  return load<ToolModel>(path, contents, [](MapReader& root, ToolModel& t) {
    const bool tool_ok = read_tool(root, t.tool);
    const bool sensors_ok = read_sensors(root, t.sensors, t.tool, tool_ok);
    const bool physics_ok = read_physics(root, t.physics);
    return tool_ok && sensors_ok && physics_ok;
  });
}

}  // namespace contourd::cell
