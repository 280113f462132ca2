#include "sections.hpp"

#include <algorithm>
#include <boost/asio/ip/address.hpp>
#include <cmath>
#include <string>
#include <utility>

#include "contourd/vocabulary/control_mode.hpp"
#include "contourd/yaml/joystick_script.hpp"

namespace contourd::config::detail {
namespace {

using control::AntiWindup;
using yaml::above;
using yaml::above_up_to;
using yaml::any_finite;
using yaml::at_least;
using yaml::between;
using yaml::Choice;
using yaml::count_text;
using yaml::describe_node;
using yaml::Diagnostics;
using yaml::element_field;
using yaml::Field;
using yaml::format_number;
using yaml::from_below;
using yaml::indexed_field;
using yaml::MapReader;
using yaml::Need;
using yaml::parse_number;
using yaml::value_text;

constexpr std::array<Choice<AntiWindup>, 3> anti_windup_choices{{
    {"none", AntiWindup::none},
    {"conditional_integration", AntiWindup::conditional_integration},
    {"back_calculation", AntiWindup::back_calculation},
}};
constexpr std::array<Choice<control::LagSource>, 2> lag_source_choices{{
    {"robot", control::LagSource::robot},
    {"configured", control::LagSource::configured},
}};
constexpr std::array<Choice<RobotInterface>, 2> robot_interface_choices{{
    {"socket", RobotInterface::socket},
    {"egm", RobotInterface::egm},
}};
constexpr std::array<Choice<SyncSource>, 3> sync_choices{{
    {"gpio", SyncSource::gpio},
    {"robot", SyncSource::robot},
    {"timer", SyncSource::timer},
}};
constexpr std::array<Choice<safety::ElapsedClock>, 2> elapsed_clock_choices{{
    {"pc_and_robot", safety::ElapsedClock::pc_and_robot},
    {"robot", safety::ElapsedClock::robot},
}};
constexpr std::array<Choice<io::IioFileAccess>, 3> file_access_choices{{
    {"auto", io::IioFileAccess::automatic},
    {"pread", io::IioFileAccess::pread},
    {"reopen", io::IioFileAccess::reopen},
}};
constexpr std::array<Choice<io::JoystickSource>, 2> joystick_choices{{
    {"sdl", io::JoystickSource::sdl},
    {"script", io::JoystickSource::script},
}};
constexpr std::array<Choice<std::string_view>, 5> log_level_choices{{
    {"trace", "trace"},
    {"debug", "debug"},
    {"info", "info"},
    {"warn", "warn"},
    {"error", "error"},
}};

// Ranges that are a matter of physics or of the hardware rather than taste.
constexpr std::array<Choice<TestAxis>, 4> test_axis_choices{{
    {"none", TestAxis::none},
    {"dz", TestAxis::dz},
    {"theta_x", TestAxis::theta_x},
    {"theta_y", TestAxis::theta_y},
}};

constexpr double max_angle_deg = 90.0;  // beyond a right angle the plate geometry is meaningless
constexpr double max_link_timeout_s = 60.0;
constexpr double max_rotate_size_mb = 1000000.0;  // 1 TB per file: beyond it, a typo
constexpr long long max_keep_files = 10000;

/// A value other keys are compared with; the comparison is skipped unless field.valid.
struct Reference {
  double value = 0.0;
  Field field;
};

/// "cycle.period_s (0.15)" or "sync.timeout_s (0.5, the default)".
std::string reference_text(const Reference& r) {
  return r.field.path + " (" + format_number(r.value) + (r.field.present ? "" : ", the default") +
         ")";
}

void require_less(Diagnostics& diag, const Field& field, double value, const Reference& bound) {
  if (!field.valid || !bound.field.valid || value < bound.value) return;
  diag.add(field.mark, field.path,
           value_text(field, value) + " must be less than " + reference_text(bound));
}

void require_greater(Diagnostics& diag, const Field& field, double value, const Reference& bound) {
  if (!field.valid || !bound.field.valid || value > bound.value) return;
  diag.add(field.mark, field.path,
           value_text(field, value) + " must be greater than " + reference_text(bound));
}

// ---- cycle ----

Reference read_cycle(MapReader& top, CycleConfig& c) {
  MapReader m = top.child("cycle", Need::required);
  const Field period_field =
      m.number("period_s", c.period_s, Need::required, between(0.001, 1.0, "s"));
  const Reference period{c.period_s, period_field};
  const Field delay = m.number("sync_delay_s", c.sync_delay_s, Need::optional, at_least(0.0, "s"));
  require_less(m.diagnostics(), delay, c.sync_delay_s, period);
  m.integer("overrun_fault_streak", c.overrun_fault_streak, Need::optional, 1, 100000);
  m.finish();
  return period;
}

// ---- control ----

/// One PID sub-controller; `unit` is the axis' error unit and key suffix ("mm" or "deg").
Reference read_pid(MapReader& control, std::string_view axis, std::string_view unit,
                   control::PidParams& p) {
  MapReader m = control.child(axis, Need::required);
  const std::string u(unit);
  m.number("P", p.P, Need::required, at_least(0.0));
  const Field gain_i = m.number("I", p.I, Need::required, at_least(0.0));
  m.number("D", p.D, Need::required, at_least(0.0));
  const Field setpoint = m.number("setpoint_" + u, p.setpoint, Need::optional, any_finite(unit));
  m.number("derivative_filter_s", p.derivative_filter_s, Need::optional, at_least(0.0, "s"));
  const Field integral_limit =
      m.number("integral_limit_" + u, p.integral_limit, Need::optional, at_least(0.0, unit));
  // Required: the default of 0 would forbid every correction.
  m.number("output_limit_" + u, p.output_limit, Need::required, above(0.0, unit));
  m.choice("anti_windup", p.anti_windup, Need::optional, anti_windup_choices);
  m.number("tracking_time_s", p.tracking_time_s, Need::optional, above(0.0, "s"));

  // A zero clamp silently switches the integral term off; make the intent explicit.
  if (gain_i.valid && integral_limit.valid && p.I > 0.0 && p.integral_limit == 0.0) {
    m.diagnostics().add(integral_limit.mark, integral_limit.path,
                        value_text(integral_limit, 0.0) +
                            " clamps the integral term to zero while " + gain_i.path + " is " +
                            format_number(p.I) + "; set a limit above 0, or I: 0");
  }
  m.finish();
  return Reference{p.setpoint, setpoint};
}

struct Setpoints {
  Reference dz, theta_x, theta_y;
};

/// control.prediction (the predictive mode).
void read_prediction(MapReader& control, control::PredictionParams& p) {
  MapReader m = control.child("prediction", Need::optional);
  m.flag("enabled", p.enabled, Need::optional);
  // lag_s counts only with lag_source configured, servo_lag_s only with robot (the documented
  // file names both; config/contourd.yaml says which applies when).
  m.choice("lag_source", p.lag_source, Need::optional, lag_source_choices);
  m.number("lag_s", p.lag_s, Need::optional, between(0.0, 5.0, "s"));
  m.number("servo_lag_s", p.servo_lag_s, Need::optional, between(0.0, 1.0, "s"));
  m.number("gain", p.gain, Need::optional, above_up_to(0.0, 1.0));
  const Field window_min =
      m.number("window_min_mm", p.window_min_mm, Need::optional, between(5.0, 1000.0, "mm"));
  const Field window =
      m.number("window_mm", p.window_mm, Need::optional, between(5.0, 1000.0, "mm"));
  if (window_min.valid && window.valid && p.window_min_mm > p.window_mm) {
    m.diagnostics().add(window_min.mark, window_min.path,
                        value_text(window_min, p.window_min_mm) + " must not exceed " +
                            reference_text(Reference{p.window_mm, window}));
  }
  m.integer("max_samples", p.max_samples, Need::optional, 1,
            control::PredictionParams::max_samples_limit);
  m.number("cubic_span_mm", p.cubic_span_mm, Need::optional, between(0.0, 1000.0, "mm"));
  const Field h_min =
      m.number("horizon_min_mm", p.horizon_min_mm, Need::optional, above_up_to(0.0, 1000.0, "mm"));
  const Field h_start = m.number("horizon_start_mm", p.horizon_start_mm, Need::optional,
                                 above_up_to(0.0, 1000.0, "mm"));
  const Field h_max =
      m.number("horizon_max_mm", p.horizon_max_mm, Need::optional, above_up_to(0.0, 1000.0, "mm"));
  require_less(m.diagnostics(), h_min, p.horizon_min_mm, Reference{p.horizon_max_mm, h_max});
  if (h_start.valid && h_min.valid && h_max.valid &&
      (p.horizon_start_mm < p.horizon_min_mm || p.horizon_start_mm > p.horizon_max_mm)) {
    m.diagnostics().add(h_start.mark, h_start.path,
                        value_text(h_start, p.horizon_start_mm) + " must lie within " +
                            format_number(p.horizon_min_mm) + " to " +
                            format_number(p.horizon_max_mm) + " mm (horizon_min_mm to " +
                            "horizon_max_mm)");
  }
  m.number("horizon_growth_mm_s", p.horizon_growth_mm_s, Need::optional, at_least(0.0, "mm/s"));
  const Field max_turn =
      m.number("max_turn_deg", p.max_turn_deg, Need::optional, above_up_to(0.0, 45.0, "deg"));
  const Field max_change = m.number("max_change_error_deg", p.max_change_error_deg, Need::optional,
                                    above_up_to(0.0, 45.0, "deg"));
  m.number("tool_stroke_mm", p.tool_stroke_mm, Need::optional, above_up_to(0.0, 100.0, "mm"));
  const Field joint_range = m.number("tool_joint_range_deg", p.tool_joint_range_deg, Need::optional,
                                     above_up_to(0.0, 90.0, "deg"));
  const Field margin =
      m.number("end_stop_margin", p.end_stop_margin, Need::optional, between(0.0, 0.5));
  // The normal's turns the speed bounds allow must fit within the joints short of their end stops.
  if (joint_range.valid && margin.valid) {
    const double usable_deg = (1.0 - p.end_stop_margin) * p.tool_joint_range_deg;
    const auto check_within = [&](const Field& f, double value) {
      if (f.valid && value > usable_deg) {
        m.diagnostics().add(f.mark, f.path,
                            value_text(f, value) + " must not exceed the joints' range short of " +
                                "their end stops, (1 - end_stop_margin) x tool_joint_range_deg = " +
                                format_number(usable_deg) + " deg");
      }
    };
    check_within(max_turn, p.max_turn_deg);
    check_within(max_change, p.max_change_error_deg);
  }
  const Field free =
      m.number("measured_free_scale", p.measured_free_scale, Need::optional, between(0.0, 10.0));
  const Field stop =
      m.number("measured_stop_scale", p.measured_stop_scale, Need::optional, between(0.0, 10.0));
  require_less(m.diagnostics(), free, p.measured_free_scale,
               Reference{p.measured_stop_scale, stop});
  m.finish();
}

Setpoints read_control(MapReader& top, control::AxisGains& g, control::PredictionParams& p) {
  MapReader m = top.child("control", Need::required);
  Setpoints s;
  s.dz = read_pid(m, "dz", "mm", g.dz);
  s.theta_x = read_pid(m, "theta_x", "deg", g.theta_x);
  s.theta_y = read_pid(m, "theta_y", "deg", g.theta_y);
  read_prediction(m, p);
  m.finish();
  return s;
}

// ---- motion ----

void read_motion(MapReader& top, control::MotionParams& p) {
  MapReader m = top.child("motion", Need::required);
  m.choice("mode", p.mode, Need::required, vocabulary::mode_names);
  const Field v_max = m.number("v_max_mm_s", p.v_max_mm_s, Need::required,
                               above_up_to(0.0, safety::hard_speed_cap_mm_s, "mm/s"));
  m.number("dz_max_mm", p.dz_max_mm, Need::optional, above(0.0, "mm"));
  m.number("theta_x_max_deg", p.theta_x_max_deg, Need::optional,
           above_up_to(0.0, max_angle_deg, "deg"));
  m.number("theta_y_max_deg", p.theta_y_max_deg, Need::optional,
           above_up_to(0.0, max_angle_deg, "deg"));
  m.number("joystick_deadzone", p.joystick_deadzone, Need::optional, from_below(0.0, 1.0));

  MapReader traded = m.child("traded", Need::optional);
  const Field take_over =
      traded.number("take_over_below", p.traded_take_over_below, Need::optional, between(0.0, 1.0));
  const Field hand_back =
      traded.number("hand_back_above", p.traded_hand_back_above, Need::optional, between(0.0, 1.0));
  require_less(m.diagnostics(), take_over, p.traded_take_over_below,
               Reference{p.traded_hand_back_above, hand_back});
  traded.finish();

  MapReader programmed = m.child("programmed", Need::optional);
  programmed.number("direction_deg", p.programmed_direction_deg, Need::optional,
                    between(-360.0, 360.0, "deg"));
  const Field speed =
      programmed.number("speed_mm_s", p.programmed_speed_mm_s, Need::optional, above(0.0, "mm/s"));
  if (speed.valid && v_max.valid && p.programmed_speed_mm_s > p.v_max_mm_s) {
    m.diagnostics().add(speed.mark, speed.path,
                        value_text(speed, p.programmed_speed_mm_s) + " must not exceed " +
                            reference_text(Reference{p.v_max_mm_s, v_max}));
  }
  programmed.finish();
  m.finish();
}

// ---- joystick ----

void read_joystick(MapReader& top, io::SdlJoystickOptions& j) {
  MapReader m = top.child("joystick", Need::optional);
  Diagnostics& diag = m.diagnostics();
  const Field source = m.choice("source", j.source, Need::optional, joystick_choices);
  m.text("device", j.device, Need::optional);
  const Field axis_x = m.integer("axis_x", j.axis_x, Need::optional, 0, io::max_sdl_control_index);
  const Field axis_y = m.integer("axis_y", j.axis_y, Need::optional, 0, io::max_sdl_control_index);
  m.flag("invert_x", j.invert_x, Need::optional);
  m.flag("invert_y", j.invert_y, Need::optional);
  const Field enable =
      m.integer("enable_button", j.enable_button, Need::optional, 0, io::max_sdl_control_index);
  const Field reset =
      m.integer("reset_button", j.reset_button, Need::optional, 0, io::max_sdl_control_index);
  if (axis_x.valid && axis_y.valid && j.axis_x == j.axis_y) {
    diag.add(axis_y.mark, axis_y.path,
             value_text(axis_y, j.axis_y) + " is the same as " + axis_x.path +
                 "; the two axes must differ");
  }
  if (enable.valid && reset.valid && j.enable_button == j.reset_button) {
    diag.add(reset.mark, reset.path,
             value_text(reset, j.reset_button) + " is the same as " + enable.path +
                 "; the two buttons must differ");
  }

  Field script;
  if (auto node = m.node("script", Need::optional, script)) {
    if (auto points = yaml::read_joystick_script(*node, script, diag))
      j.script = std::move(*points);
    if (source.valid && j.source == io::JoystickSource::script && node->IsSequence() &&
        node->size() == 0) {
      diag.add(script.mark, script.path, "must not be empty when joystick.source is script");
    }
  } else if (source.valid && j.source == io::JoystickSource::script) {
    diag.add(script.mark, script.path, "required when joystick.source is script");
  }
  m.finish();
}

// ---- sensors ----

void read_calibration(const YAML::Node& node, const Field& field, std::string_view unit,
                      Diagnostics& diag, std::array<io::IioCalibrationPoint, 2>& out) {
  if (!node.IsSequence() || node.size() != 2) {
    diag.add(field.mark, field.path,
             "expected two points [[mV, value], [mV, value]], got " +
                 (node.IsSequence() ? count_text(node.size(), "point") : describe_node(node)));
    return;
  }
  bool all_valid = true;
  for (std::size_t i = 0; i < 2; ++i) {
    const YAML::Node point = node[i];
    const Field pf = indexed_field(field, point, i);
    if (!point.IsSequence() || point.size() != 2) {
      diag.add(pf.mark, pf.path,
               "expected [mV, value], got " +
                   (point.IsSequence() ? count_text(point.size(), "value") : describe_node(point)));
      all_valid = false;
      continue;
    }
    const auto mv =
        parse_number(point[0], element_field(pf, point[0], "mV"), diag, any_finite("mV"));
    const auto value =
        parse_number(point[1], element_field(pf, point[1], "value"), diag, any_finite(unit));
    if (mv && value) {
      out[i] = io::IioCalibrationPoint{*mv, *value};
    } else {
      all_valid = false;
    }
  }
  if (!all_valid) return;
  if (out[0].mV == out[1].mV) {
    diag.add(
        field.mark, field.path,
        "both points are at " + format_number(out[0].mV) + " mV; the two mV values must differ");
  } else if (out[0].value == out[1].value) {
    diag.add(field.mark, field.path,
             "both points give " + format_number(out[0].value) + " " + std::string(unit) +
                 "; every reading would map to the same value");
  }
}

/// Returns the channel index field, for the check that the three channels differ.
Field read_channel(MapReader& channels, std::string_view name, std::string_view unit,
                   io::IioChannelOptions& c) {
  MapReader m = channels.child(name, Need::required);
  const Field index = m.integer("index", c.index, Need::required, 0, io::max_iio_channel);
  Field calibration;
  if (auto node = m.node("calibration", Need::required, calibration)) {
    read_calibration(*node, calibration, unit, m.diagnostics(), c.calibration);
  }
  const Field min_mv = m.number("min_mV", c.min_mV, Need::optional, any_finite("mV"));
  const Field max_mv = m.number("max_mV", c.max_mV, Need::optional, any_finite("mV"));
  require_greater(m.diagnostics(), max_mv, c.max_mV, Reference{c.min_mV, min_mv});
  m.finish();
  return index;
}

struct SensorRanges {
  Reference dz, theta;
};

SensorRanges read_sensors(MapReader& top, SensorsConfig& s) {
  MapReader m = top.child("sensors", Need::required);
  m.text("sysfs_root", s.sysfs_root, Need::optional);
  m.text("device", s.device, Need::optional);
  m.choice("file_access", s.file_access, Need::optional, file_access_choices);
  m.number("stuck_after_s", s.stuck_after_s, Need::optional, above(0.0, "s"));
  const Field dz_range = m.number("dz_range_mm", s.dz_range_mm, Need::optional, above(0.0, "mm"));
  const Field theta_range = m.number("theta_range_deg", s.theta_range_deg, Need::optional,
                                     above_up_to(0.0, max_angle_deg, "deg"));

  MapReader channels = m.child("channels", Need::required);
  const std::array<Field, 3> index{read_channel(channels, "dz", "mm", s.dz),
                                   read_channel(channels, "theta_x", "deg", s.theta_x),
                                   read_channel(channels, "theta_y", "deg", s.theta_y)};
  const std::array<unsigned, 3> value{s.dz.index, s.theta_x.index, s.theta_y.index};
  for (std::size_t later = 1; later < 3; ++later) {
    for (std::size_t earlier = 0; earlier < later; ++earlier) {
      if (!index[later].valid || !index[earlier].valid || value[later] != value[earlier]) continue;
      m.diagnostics().add(index[later].mark, index[later].path,
                          std::to_string(value[later]) + " is already used by " +
                              index[earlier].path + "; each channel needs its own index");
      break;
    }
  }
  channels.finish();
  m.finish();
  return SensorRanges{Reference{s.dz_range_mm, dz_range},
                      Reference{s.theta_range_deg, theta_range}};
}

/// A set point the sensor cannot reach without a fault would never settle.
void check_setpoint(Diagnostics& diag, const Reference& setpoint, const Reference& range,
                    std::string_view unit) {
  if (!setpoint.field.valid || !range.field.valid) return;
  if (std::abs(setpoint.value) < range.value) return;
  const std::string r = format_number(range.value);
  diag.add(setpoint.field.mark, setpoint.field.path,
           value_text(setpoint.field, setpoint.value) + " is beyond " + reference_text(range) +
               "; allowed more than -" + r + " and less than " + r + " " + std::string(unit));
}

// ---- robot, sync ----

void read_robot(MapReader& top, RobotConfig& r) {
  MapReader m = top.child("robot", Need::required);
  m.text("host", r.host, Need::required);
  m.integer("port", r.port, Need::optional, 1, 65535);
  m.number("connect_timeout_s", r.connect_timeout_s, Need::optional,
           above_up_to(0.0, max_link_timeout_s, "s"));
  m.number("reconnect_backoff_max_s", r.reconnect_backoff_max_s, Need::optional,
           above_up_to(0.0, max_link_timeout_s, "s"));
  m.number("io_timeout_s", r.io_timeout_s, Need::optional,
           above_up_to(0.0, max_link_timeout_s, "s"));
  m.integer("max_commands_behind", r.max_commands_behind, Need::optional, 1, 100);
  m.choice("interface", r.interface, Need::optional, robot_interface_choices);
  MapReader egm = m.child("egm", Need::optional);
  egm.integer("port", r.egm.port, Need::optional, 1, 65535);
  const Field listen = egm.text("listen_address", r.egm.listen_address, Need::optional, true);
  if (listen.valid && !r.egm.listen_address.empty()) {
    boost::system::error_code not_an_address;
    boost::asio::ip::make_address(r.egm.listen_address, not_an_address);
    if (not_an_address) {
      m.diagnostics().add(listen.mark, listen.path,
                          "'" + r.egm.listen_address +
                              "' is no numeric IPv4 or IPv6 address; allowed: \"\" (the address "
                              "that routes to robot.host) or a numeric local address (0.0.0.0 "
                              "or :: for every interface)");
    }
  }
  egm.number("timeout_s", r.egm.timeout_s, Need::optional,
             above_up_to(0.0, max_link_timeout_s, "s"));
  egm.integer("max_seqno_gap", r.egm.max_seqno_gap, Need::optional, 1, 1000);
  egm.number("max_tracking_error_mm", r.egm.max_tracking_error_mm, Need::optional,
             above_up_to(0.0, 1000.0, "mm"));
  egm.finish();
  m.finish();
  r.egm.host = r.host;
}

void read_sync(MapReader& top, const Reference& period, SyncConfig& s) {
  MapReader m = top.child("sync", Need::required);
  m.choice("source", s.source, Need::required, sync_choices);
  const Field timeout =
      m.number("timeout_s", s.timeout_s, Need::optional, above_up_to(0.0, max_link_timeout_s, "s"));
  require_greater(m.diagnostics(), timeout, s.timeout_s, period);
  MapReader gpio = m.child("gpio", Need::optional);
  gpio.text("chip", s.gpio.chip, Need::optional);
  gpio.integer("line", s.gpio.line, Need::optional, 0, io::max_gpio_line);
  const Field min_interval =
      gpio.number("min_interval_s", s.gpio.min_interval_s, Need::optional, above(0.0, "s"));
  // Only the line's edges are held to it: with another source the key is the line's for later.
  if (s.source == SyncSource::gpio) {
    require_less(m.diagnostics(), min_interval, s.gpio.min_interval_s, period);
  }
  // The socket module's rising edges are 15 ms apart while its look-ahead fills (rapid/README.md,
  // "Pulse"); a bouncing contact or a glitch gives a second edge within a millisecond or two.
  if (!min_interval.present) {
    s.gpio.min_interval_s = std::min(io::default_min_edge_interval_s, period.value / 2.0);
  }
  gpio.finish();
  m.finish();
}

// ---- telemetry, safety, realtime ----

void read_telemetry(MapReader& top, TelemetryConfig& t) {
  MapReader m = top.child("telemetry", Need::optional);
  m.text("csv_path", t.csv_path, Need::optional, /*allow_empty=*/true);
  m.integer("queue_capacity", t.queue_capacity, Need::optional, 16, 1048576);
  std::string_view level = t.log_level;
  if (m.choice("log_level", level, Need::optional, log_level_choices).valid) {
    t.log_level = std::string(level);
  }
  // No "0 = unbounded": the point of rotating is that the telemetry cannot fill the disk.
  m.number("rotate_size_mb", t.rotate_size_mb, Need::optional,
           above_up_to(0.0, max_rotate_size_mb, "MB"));
  m.integer("keep_files", t.keep_files, Need::optional, 0, max_keep_files);
  m.flag("rotate_at_start", t.rotate_at_start, Need::optional);
  m.finish();
}

/// "host:port": host an IPv4 literal, "localhost" or a bracketed IPv6 literal ("[::1]:8080").
/// Fills `h` and returns nullptr, or returns what is wrong with `text`.
const char* parse_listen(std::string_view text, HmiConfig& h) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos || colon + 1 == text.size()) return "has no port";
  std::string_view host = text.substr(0, colon);
  const std::string_view port = text.substr(colon + 1);
  int p = 0;
  for (const char c : port) {
    if (c < '0' || c > '9' || p > 65535) return "the port is not a number from 0 to 65535";
    p = p * 10 + (c - '0');
  }
  if (p > 65535) return "the port is beyond 65535";
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
    boost::system::error_code ec;
    boost::asio::ip::make_address_v6(std::string(host), ec);
    if (ec) return "the host in brackets is not an IPv6 address";
  } else if (host != "localhost") {
    boost::system::error_code ec;
    boost::asio::ip::make_address_v4(std::string(host), ec);
    if (ec) return "the host is not an IPv4 address or localhost (IPv6: in brackets, [::1]:8080)";
  }
  h.address = host == "localhost" ? "127.0.0.1" : std::string(host);
  h.port = p;
  return nullptr;
}

void read_hmi(MapReader& top, HmiConfig& h) {
  MapReader m = top.child("hmi", Need::optional);
  std::string listen = h.address + ":" + std::to_string(h.port);
  const Field field = m.text("listen", listen, Need::optional, /*allow_empty=*/true);
  if (field.present && field.valid) {
    if (listen.empty()) {
      h.enabled = false;
    } else if (const char* why = parse_listen(listen, h)) {
      m.diagnostics().add(field.mark, field.path,
                          "'" + yaml::shorten(yaml::printable(listen)) + "': " + why +
                              "; allowed: \"\" (no HMI) or ADDRESS:PORT, e.g. 127.0.0.1:8080 "
                              "(port 0: any free port)");
    }
  }
  m.text("token_file", h.token_file, Need::optional, /*allow_empty=*/true);
  Field hosts_field;
  if (const auto hosts = m.node("allowed_hosts", Need::optional, hosts_field)) {
    Diagnostics& diag = m.diagnostics();
    const char* allowed =
        "allowed: a list of host names (letters, digits, '-' and '.') or IP addresses, e.g. "
        "[cell-pc, cell-pc.plant.example, 192.168.1.20]";
    if (!hosts->IsSequence()) {
      diag.add(hosts_field.mark, hosts_field.path,
               "expected a list, got " + describe_node(*hosts) + "; " + allowed);
    } else {
      std::vector<std::string> names;
      for (std::size_t i = 0; i < hosts->size(); ++i) {
        const YAML::Node n = (*hosts)[i];
        const std::string name = n.IsScalar() ? n.Scalar() : std::string();
        boost::system::error_code not_an_address;
        boost::asio::ip::make_address(name, not_an_address);
        const bool plain_name = !name.empty() && name.find_first_not_of(
                                                     "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRS"
                                                     "TUVWXYZ0123456789-.") == std::string::npos;
        if (!plain_name && not_an_address) {
          const Field at = indexed_field(hosts_field, n, i);
          diag.add(at.mark, at.path,
                   (n.IsScalar() ? "'" + yaml::shorten(yaml::printable(name)) + "' is no host name"
                                 : "expected a host name, got " + describe_node(n)) +
                       "; " + allowed);
        } else {
          names.push_back(name);
        }
      }
      h.allowed_hosts = std::move(names);
    }
  }
  MapReader tls = m.child("tls", Need::optional);
  const Field cert = tls.text("cert_file", h.tls_cert_file, Need::optional, /*allow_empty=*/true);
  const Field key = tls.text("key_file", h.tls_key_file, Need::optional, /*allow_empty=*/true);
  if (h.tls_cert_file.empty() != h.tls_key_file.empty()) {
    const Field& given = h.tls_cert_file.empty() ? key : cert;
    tls.diagnostics().add(
        given.mark, given.path,
        std::string(h.tls_cert_file.empty() ? "hmi.tls.cert_file" : "hmi.tls.key_file") +
            " is missing; allowed: both cert_file and key_file (HTTPS), or "
            "neither (plain HTTP)");
  }
  tls.finish();
  m.finish();
}

void read_box(MapReader& m, std::string_view key, std::array<double, 2>& out) {
  Field field;
  const auto node = m.node(key, Need::optional, field);
  if (!node) return;
  Diagnostics& diag = m.diagnostics();
  if (!node->IsSequence() || node->size() != 2) {
    diag.add(field.mark, field.path,
             "expected [min, max] in mm, got " +
                 (node->IsSequence() ? count_text(node->size(), "value") : describe_node(*node)));
    return;
  }
  const auto lo =
      parse_number((*node)[0], indexed_field(field, (*node)[0], 0), diag, any_finite("mm"));
  const auto hi =
      parse_number((*node)[1], indexed_field(field, (*node)[1], 1), diag, any_finite("mm"));
  if (!lo || !hi) return;
  out = {*lo, *hi};
  if (*lo >= *hi) {
    diag.add(field.mark, field.path,
             "min " + format_number(*lo) + " must be less than max " + format_number(*hi));
  } else if (*lo > 0.0 || *hi < 0.0) {
    diag.add(field.mark, field.path,
             "[" + format_number(*lo) + ", " + format_number(*hi) +
                 "] does not contain 0, the start pose; min must be 0 or less and max 0 or more");
  }
}

Field read_safety(MapReader& top, safety::CommandLimits& s) {
  MapReader m = top.child("safety", Need::optional);
  m.number("max_step_mm", s.max_step_mm, Need::optional, above_up_to(0.0, 100.0, "mm"));
  m.number("max_rotation_step_deg", s.max_rotation_step_deg, Need::optional,
           above_up_to(0.0, 30.0, "deg"));
  read_box(m, "workspace_x_mm", s.workspace_x_mm);
  read_box(m, "workspace_y_mm", s.workspace_y_mm);
  read_box(m, "workspace_z_mm", s.workspace_z_mm);
  const Field clock =
      m.choice("elapsed_clock", s.elapsed_clock, Need::optional, elapsed_clock_choices);
  m.finish();
  return clock;
}

/// realtime.helper_cpus: distinct CPU numbers, none of them the cycle's (`cpu`, read before).
void read_helper_cpus(MapReader& m, const Field& cpu, RealtimeConfig& r) {
  Field field;
  const auto node = m.node("helper_cpus", Need::optional, field);
  if (!node) return;
  Diagnostics& diag = m.diagnostics();
  if (!node->IsSequence()) {
    diag.add(field.mark, field.path,
             "expected a list, got " + describe_node(*node) +
                 "; allowed: a list of CPU numbers 0 to 1023 other than realtime.cpu, e.g. [0, "
                 "2], or [] (every CPU but realtime.cpu)");
    return;
  }
  std::vector<int> cpus;
  bool all_valid = true;
  for (std::size_t i = 0; i < node->size(); ++i) {
    const YAML::Node n = (*node)[i];
    const Field at = indexed_field(field, n, i);
    const auto v = yaml::parse_integer(n, at, diag, 0, 1023);
    if (!v) {
      all_valid = false;
      continue;
    }
    const int c = static_cast<int>(*v);
    bool listed = false;
    for (const int seen : cpus) listed = listed || seen == c;
    if (listed) {
      diag.add(at.mark, at.path, "CPU " + std::to_string(c) + " is listed twice; name each once");
      all_valid = false;
    } else if (cpu.valid && c == r.cpu) {
      diag.add(at.mark, at.path,
               "CPU " + std::to_string(c) +
                   " is realtime.cpu, the cycle's own; the helper threads must stay off it "
                   "(allowed: the other CPUs, 0 to 1023)");
      all_valid = false;
    } else {
      cpus.push_back(c);
    }
  }
  if (!all_valid) return;
  if (!cpus.empty() && cpu.valid && r.cpu < 0) {
    diag.add(field.mark, field.path,
             "a list needs realtime.cpu, the cycle's CPU, which is " + value_text(cpu, r.cpu) +
                 ": without one the helper threads are not restricted; set realtime.cpu or "
                 "leave this []");
    return;
  }
  r.helper_cpus = std::move(cpus);
}

void read_realtime(MapReader& top, RealtimeConfig& r) {
  MapReader m = top.child("realtime", Need::optional);
  m.flag("sched_fifo", r.sched_fifo, Need::optional);
  m.integer("priority", r.priority, Need::optional, 1, 99);
  m.flag("lock_memory", r.lock_memory, Need::optional);
  const Field cpu = m.integer("cpu", r.cpu, Need::optional, -1, 1023);
  read_helper_cpus(m, cpu, r);
  m.integer("cpu_dma_latency_us", r.cpu_dma_latency_us, Need::optional, -1, 1000000);
  m.finish();
}

void read_service(MapReader& top, ServiceConfig& s) {
  MapReader m = top.child("service", Need::optional);
  std::string lock_file = s.lock_file;
  const Field field = m.text("lock_file", lock_file, Need::optional, /*allow_empty=*/true);
  if (field.present && field.valid) {
    const char* why = nullptr;
    if (!lock_file.empty() && lock_file.front() != '/') {
      why = "not an absolute path";
    } else if (!lock_file.empty() && lock_file.back() == '/') {
      why = "names a directory, not a file";
    }
    if (why != nullptr) {
      m.diagnostics().add(field.mark, field.path,
                          "'" + yaml::shorten(yaml::printable(lock_file)) + "': " + why +
                              "; allowed: an absolute path, e.g. /run/contourd/contourd.lock, or "
                              "\"\" (no single-instance lock: tests and development only)");
    } else {
      s.lock_file = std::move(lock_file);
    }
  }
  m.finish();
}

/// The test signal's amplitude as a Reference, for the range check against the sensor range.
Reference read_test_signal(MapReader& top, TestSignalConfig& t) {
  MapReader m = top.child("test_signal", Need::optional);
  m.choice("axis", t.axis, Need::optional, test_axis_choices);
  const Field amplitude = m.number("amplitude", t.amplitude, Need::optional, at_least(0.0));
  m.number("frequency_hz", t.frequency_hz, Need::optional, between(0.01, 10.0, "Hz"));
  m.finish();
  return Reference{t.amplitude, amplitude};
}

}  // namespace

void read_config(MapReader& top, Config& out) {
  const Reference period = read_cycle(top, out.cycle);
  const Setpoints setpoints = read_control(top, out.control, out.prediction);
  read_motion(top, out.motion);
  read_joystick(top, out.joystick);
  const SensorRanges ranges = read_sensors(top, out.sensors);
  read_robot(top, out.robot);
  read_sync(top, period, out.sync);
  read_telemetry(top, out.telemetry);
  read_hmi(top, out.hmi);
  const Field elapsed_clock = read_safety(top, out.safety);
  read_realtime(top, out.realtime);
  read_service(top, out.service);
  const Reference amplitude = read_test_signal(top, out.test_signal);
  top.finish();

  Diagnostics& diag = top.diagnostics();
  // Without the robot's syncs the cycle has no robot clock to measure the elapsed time by.
  if (elapsed_clock.valid && out.safety.elapsed_clock == safety::ElapsedClock::robot &&
      out.sync.source != SyncSource::robot) {
    diag.add(
        elapsed_clock.mark, elapsed_clock.path,
        "robot needs sync.source: robot (the robot's clock comes with its syncs); with another "
        "sync source use pc_and_robot");
  }
  check_setpoint(diag, setpoints.dz, ranges.dz, "mm");
  check_setpoint(diag, setpoints.theta_x, ranges.theta, "deg");
  check_setpoint(diag, setpoints.theta_y, ranges.theta, "deg");

  // The square wave's peaks are set points too: they must stay inside the compliance range.
  const TestSignalConfig& t = out.test_signal;
  if (t.axis != TestAxis::none && amplitude.field.valid) {
    const bool dz = t.axis == TestAxis::dz;
    const Reference& base =
        dz ? setpoints.dz : (t.axis == TestAxis::theta_x ? setpoints.theta_x : setpoints.theta_y);
    const Reference& range = dz ? ranges.dz : ranges.theta;
    if (base.field.valid && range.field.valid &&
        std::abs(base.value) + t.amplitude >= range.value) {
      diag.add(amplitude.field.mark, amplitude.field.path,
               value_text(amplitude.field, t.amplitude) + " around the set point " +
                   format_number(base.value) + " reaches " + reference_text(range) +
                   "; allowed |set point| + amplitude less than " + format_number(range.value) +
                   (dz ? " mm" : " deg"));
    }
  }
}

}  // namespace contourd::config::detail
