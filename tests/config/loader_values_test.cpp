// Valid files: the shipped config, a file with every key set, and the minimal file with defaults.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>

#include "contourd/config/loader.hpp"
#include "minimal_config.hpp"

namespace contourd::config {
namespace {

using control::AntiWindup;
using control::Mode;

const std::string shipped_path = CONTOURD_SOURCE_DIR "/config/contourd.yaml";
const std::string all_keys_path = CONTOURD_SOURCE_DIR "/tests/config/data/all_keys.yaml";

Config load_ok(const std::string& path) {
  const LoadResult r = load_file(path);
  EXPECT_TRUE(r.ok()) << r.error().str();
  return r.ok() ? r.value() : Config{};
}

Config load_ok_text(const std::string& text) {
  const LoadResult r = load_string(text, "t.yaml");
  EXPECT_TRUE(r.ok()) << r.error().str();
  return r.ok() ? r.value() : Config{};
}

void expect_point(const io::IioCalibrationPoint& p, double mV, double value) {
  EXPECT_DOUBLE_EQ(p.mV, mV);
  EXPECT_DOUBLE_EQ(p.value, value);
}

TEST(ConfigLoaderValues, ShippedConfigLoadsWithItsValues) {
  const Config c = load_ok(shipped_path);
  EXPECT_EQ(c.source_path, shipped_path);

  EXPECT_DOUBLE_EQ(c.cycle.period_s, 0.150);
  EXPECT_DOUBLE_EQ(c.cycle.sync_delay_s, 0.010);
  EXPECT_EQ(c.cycle.overrun_fault_streak, 5);

  // The gains the cell holds to the paper's criteria with this file (tests/cell).
  EXPECT_DOUBLE_EQ(c.control.dz.P, 0.1);
  EXPECT_DOUBLE_EQ(c.control.dz.I, 0.0);
  EXPECT_DOUBLE_EQ(c.control.dz.D, 0.0);
  EXPECT_DOUBLE_EQ(c.control.dz.setpoint, 0.0);
  EXPECT_DOUBLE_EQ(c.control.dz.derivative_filter_s, 0.0);
  EXPECT_DOUBLE_EQ(c.control.dz.integral_limit, 0.0);
  EXPECT_DOUBLE_EQ(c.control.dz.output_limit, 5.0);
  EXPECT_EQ(c.control.dz.anti_windup, AntiWindup::conditional_integration);
  EXPECT_DOUBLE_EQ(c.control.dz.tracking_time_s, 1.0);
  for (const control::PidParams* p : {&c.control.theta_x, &c.control.theta_y}) {
    EXPECT_DOUBLE_EQ(p->P, 0.1);
    EXPECT_DOUBLE_EQ(p->I, 0.0);
    EXPECT_DOUBLE_EQ(p->D, 0.0);
    EXPECT_DOUBLE_EQ(p->integral_limit, 0.0);
    EXPECT_DOUBLE_EQ(p->output_limit, 3.0);
  }

  EXPECT_EQ(c.motion.mode, Mode::shared);
  EXPECT_DOUBLE_EQ(c.motion.v_max_mm_s, 100.0);
  EXPECT_DOUBLE_EQ(c.motion.dz_max_mm, 3.0);
  EXPECT_DOUBLE_EQ(c.motion.theta_x_max_deg, 5.0);
  EXPECT_DOUBLE_EQ(c.motion.theta_y_max_deg, 5.0);
  EXPECT_DOUBLE_EQ(c.motion.traded_take_over_below, 0.3);
  EXPECT_DOUBLE_EQ(c.motion.traded_hand_back_above, 0.7);
  EXPECT_DOUBLE_EQ(c.motion.programmed_speed_mm_s, 75.0);

  EXPECT_EQ(c.joystick.source, io::JoystickSource::sdl);
  EXPECT_EQ(c.joystick.device, "0");
  EXPECT_TRUE(c.joystick.invert_y);
  EXPECT_TRUE(c.joystick.script.empty());

  EXPECT_EQ(c.sensors.sysfs_root, "/sys/bus/iio/devices");
  EXPECT_EQ(c.sensors.device, "0");
  EXPECT_EQ(c.sensors.file_access, io::IioFileAccess::automatic);
  EXPECT_EQ(c.sensors.dz.index, 0u);
  EXPECT_EQ(c.sensors.theta_x.index, 1u);
  EXPECT_EQ(c.sensors.theta_y.index, 2u);
  expect_point(c.sensors.dz.calibration[0], 0.0, -15.0);
  expect_point(c.sensors.dz.calibration[1], 3300.0, 15.0);
  expect_point(c.sensors.theta_x.calibration[0], 0.0, -30.0);
  expect_point(c.sensors.theta_y.calibration[1], 3300.0, 30.0);

  EXPECT_EQ(c.robot.host, "192.168.125.1");
  EXPECT_EQ(c.robot.port, 11020);
  EXPECT_EQ(c.sync.source, SyncSource::gpio);
  EXPECT_DOUBLE_EQ(c.sync.timeout_s, 1.0);  // a 25 % override's syncs come 0.6 s apart
  EXPECT_EQ(c.sync.gpio.chip, "gpiochip0");
  EXPECT_EQ(c.telemetry.log_level, "info");
  EXPECT_DOUBLE_EQ(c.telemetry.rotate_size_mb, 100.0);
  EXPECT_EQ(c.telemetry.keep_files, 10);
  EXPECT_TRUE(c.telemetry.rotate_at_start);
  EXPECT_DOUBLE_EQ(c.safety.workspace_z_mm[0], -100.0);
  EXPECT_EQ(c.realtime.priority, 80);
  EXPECT_EQ(c.service.lock_file, "/run/contourd/contourd.lock");
}

/// Every key path (maps only; lists are values) of a YAML file, e.g. "control.dz.P".
void collect_keys(const YAML::Node& node, const std::string& prefix, std::set<std::string>& out) {
  if (!node.IsMap()) return;
  for (const auto& kv : node) {
    const std::string path = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    out.insert(path);
    collect_keys(kv.second, path, out);
  }
}

TEST(ConfigLoaderValues, ShippedConfigNamesEveryKey) {
  // all_keys.yaml sets every field (the next test proves each lands), so the shipped file must
  // hold exactly the same key paths.
  std::set<std::string> shipped, all;
  collect_keys(YAML::LoadFile(shipped_path), "", shipped);
  collect_keys(YAML::LoadFile(all_keys_path), "", all);
  EXPECT_EQ(shipped, all);
  // 13 sections, 3 subsections (control.prediction, robot.egm, hmi.tls) and 137 keys
  EXPECT_EQ(all.size(), 157u);
}

TEST(ConfigLoaderValues, PredictionIsOffUnlessEnabled) {
  EXPECT_FALSE(load_ok_text(std::string(test::minimal_yaml)).prediction.enabled);
  const Config on = load_ok_text(test::minimal_with(
      "  theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n",
      "  theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n  prediction: {enabled: true}\n"));
  EXPECT_TRUE(on.prediction.enabled);
  EXPECT_EQ(on.prediction, (control::PredictionParams{.enabled = true}));
}

TEST(ConfigLoaderValues, EveryKeyReachesItsField) {
  const Config c = load_ok(all_keys_path);

  EXPECT_DOUBLE_EQ(c.cycle.period_s, 0.004);
  EXPECT_DOUBLE_EQ(c.cycle.sync_delay_s, 0.001);
  EXPECT_EQ(c.cycle.overrun_fault_streak, 7);

  const control::PidParams& dz = c.control.dz;
  EXPECT_DOUBLE_EQ(dz.P, 0.5);
  EXPECT_DOUBLE_EQ(dz.I, 0.1);
  EXPECT_DOUBLE_EQ(dz.D, 0.05);
  EXPECT_DOUBLE_EQ(dz.setpoint, 1.5);
  EXPECT_DOUBLE_EQ(dz.derivative_filter_s, 0.02);
  EXPECT_DOUBLE_EQ(dz.integral_limit, 0.8);
  EXPECT_DOUBLE_EQ(dz.output_limit, 4.0);
  EXPECT_EQ(dz.anti_windup, AntiWindup::back_calculation);
  EXPECT_DOUBLE_EQ(dz.tracking_time_s, 0.5);
  const control::PidParams& tx = c.control.theta_x;
  EXPECT_DOUBLE_EQ(tx.P, 0.3);
  EXPECT_DOUBLE_EQ(tx.I, 0.03);
  EXPECT_DOUBLE_EQ(tx.D, 0.01);
  EXPECT_DOUBLE_EQ(tx.setpoint, -2.0);
  EXPECT_DOUBLE_EQ(tx.derivative_filter_s, 0.04);
  EXPECT_DOUBLE_EQ(tx.integral_limit, 0.6);
  EXPECT_DOUBLE_EQ(tx.output_limit, 1.5);
  EXPECT_EQ(tx.anti_windup, AntiWindup::none);
  EXPECT_DOUBLE_EQ(tx.tracking_time_s, 2.0);
  const control::PidParams& ty = c.control.theta_y;
  EXPECT_DOUBLE_EQ(ty.P, 0.35);
  EXPECT_DOUBLE_EQ(ty.I, 0.04);
  EXPECT_DOUBLE_EQ(ty.D, 0.02);
  EXPECT_DOUBLE_EQ(ty.setpoint, 3.0);
  EXPECT_DOUBLE_EQ(ty.derivative_filter_s, 0.06);
  EXPECT_DOUBLE_EQ(ty.integral_limit, 0.7);
  EXPECT_DOUBLE_EQ(ty.output_limit, 2.5);
  EXPECT_EQ(ty.anti_windup, AntiWindup::back_calculation);
  EXPECT_DOUBLE_EQ(ty.tracking_time_s, 3.0);
  const control::PredictionParams& pr = c.prediction;
  EXPECT_FALSE(pr.enabled);  // with robot.interface egm it must be (the next test sets it)
  EXPECT_EQ(pr.lag_source, control::LagSource::configured);
  EXPECT_DOUBLE_EQ(pr.lag_s, 0.6);
  EXPECT_DOUBLE_EQ(pr.servo_lag_s, 0.05);
  EXPECT_DOUBLE_EQ(pr.gain, 0.4);
  EXPECT_DOUBLE_EQ(pr.window_mm, 90.0);
  EXPECT_DOUBLE_EQ(pr.window_min_mm, 25.0);
  EXPECT_EQ(pr.max_samples, 12u);
  EXPECT_DOUBLE_EQ(pr.cubic_span_mm, 45.0);
  EXPECT_DOUBLE_EQ(pr.horizon_start_mm, 40.0);
  EXPECT_DOUBLE_EQ(pr.horizon_min_mm, 8.0);
  EXPECT_DOUBLE_EQ(pr.horizon_max_mm, 120.0);
  EXPECT_DOUBLE_EQ(pr.horizon_growth_mm_s, 15.0);
  EXPECT_DOUBLE_EQ(pr.max_turn_deg, 9.0);
  EXPECT_DOUBLE_EQ(pr.measured_free_scale, 1.4);
  EXPECT_DOUBLE_EQ(pr.measured_stop_scale, 2.2);
  EXPECT_DOUBLE_EQ(pr.max_change_error_deg, 5.0);
  EXPECT_DOUBLE_EQ(pr.tool_stroke_mm, 9.0);
  EXPECT_DOUBLE_EQ(pr.tool_joint_range_deg, 14.0);
  EXPECT_DOUBLE_EQ(pr.end_stop_margin, 0.2);

  const control::MotionParams& m = c.motion;
  EXPECT_EQ(m.mode, Mode::traded);
  EXPECT_DOUBLE_EQ(m.v_max_mm_s, 120.0);
  EXPECT_DOUBLE_EQ(m.dz_max_mm, 8.0);
  EXPECT_DOUBLE_EQ(m.theta_x_max_deg, 15.0);
  EXPECT_DOUBLE_EQ(m.theta_y_max_deg, 16.0);
  EXPECT_DOUBLE_EQ(m.joystick_deadzone, 0.1);
  EXPECT_DOUBLE_EQ(m.traded_take_over_below, 0.2);
  EXPECT_DOUBLE_EQ(m.traded_hand_back_above, 0.8);
  EXPECT_DOUBLE_EQ(m.programmed_direction_deg, 45.0);
  EXPECT_DOUBLE_EQ(m.programmed_speed_mm_s, 60.0);

  const io::SdlJoystickOptions& j = c.joystick;
  EXPECT_EQ(j.source, io::JoystickSource::script);
  EXPECT_EQ(j.device, "Logitech Extreme 3D");
  EXPECT_EQ(j.axis_x, 2);
  EXPECT_EQ(j.axis_y, 3);
  EXPECT_TRUE(j.invert_x);
  EXPECT_FALSE(j.invert_y);
  EXPECT_EQ(j.enable_button, 4);
  EXPECT_EQ(j.reset_button, 5);
  ASSERT_EQ(j.script.size(), 3u);
  EXPECT_DOUBLE_EQ(j.script[0].t_s, 0.0);
  EXPECT_FALSE(j.script[0].enable);
  EXPECT_DOUBLE_EQ(j.script[1].t_s, 0.5);
  EXPECT_DOUBLE_EQ(j.script[1].jx, 0.25);
  EXPECT_DOUBLE_EQ(j.script[1].jy, -0.5);
  EXPECT_TRUE(j.script[1].enable);  // written as 1
  EXPECT_DOUBLE_EQ(j.script[2].t_s, 1.5);
  EXPECT_DOUBLE_EQ(j.script[2].jx, -1.0);
  EXPECT_DOUBLE_EQ(j.script[2].jy, 1.0);
  EXPECT_TRUE(j.script[2].enable);

  const SensorsConfig& s = c.sensors;
  EXPECT_EQ(s.sysfs_root, "/tmp/iio");
  EXPECT_EQ(s.device, "ads1115");
  EXPECT_EQ(s.file_access, io::IioFileAccess::pread);
  EXPECT_DOUBLE_EQ(s.stuck_after_s, 1.5);
  EXPECT_DOUBLE_EQ(s.dz_range_mm, 11.0);
  EXPECT_DOUBLE_EQ(s.theta_range_deg, 24.0);
  EXPECT_EQ(s.dz.index, 3u);
  expect_point(s.dz.calibration[0], 100.0, -14.0);
  expect_point(s.dz.calibration[1], 3200.0, 14.0);
  EXPECT_DOUBLE_EQ(s.dz.min_mV, 50.0);
  EXPECT_DOUBLE_EQ(s.dz.max_mV, 3250.0);
  EXPECT_EQ(s.theta_x.index, 4u);
  expect_point(s.theta_x.calibration[0], 200.0, -28.0);
  expect_point(s.theta_x.calibration[1], 3100.0, 28.0);
  EXPECT_DOUBLE_EQ(s.theta_x.min_mV, 60.0);
  EXPECT_DOUBLE_EQ(s.theta_x.max_mV, 3240.0);
  EXPECT_EQ(s.theta_y.index, 5u);
  expect_point(s.theta_y.calibration[0], 300.0, -27.0);
  expect_point(s.theta_y.calibration[1], 3000.0, 27.0);
  EXPECT_DOUBLE_EQ(s.theta_y.min_mV, 70.0);
  EXPECT_DOUBLE_EQ(s.theta_y.max_mV, 3230.0);

  EXPECT_EQ(c.robot.host, "10.0.0.2");
  EXPECT_EQ(c.robot.port, 12000);
  EXPECT_DOUBLE_EQ(c.robot.connect_timeout_s, 0.5);
  EXPECT_DOUBLE_EQ(c.robot.reconnect_backoff_max_s, 4.0);
  EXPECT_DOUBLE_EQ(c.robot.io_timeout_s, 0.001);
  EXPECT_EQ(c.robot.max_commands_behind, 6);
  EXPECT_EQ(c.robot.interface, RobotInterface::egm);
  EXPECT_EQ(c.robot.egm.host, "10.0.0.2");  // robot.host
  EXPECT_EQ(c.robot.egm.port, 6600);
  EXPECT_EQ(c.robot.egm.listen_address, "10.0.0.1");
  EXPECT_DOUBLE_EQ(c.robot.egm.timeout_s, 0.2);
  EXPECT_EQ(c.robot.egm.max_seqno_gap, 9u);
  EXPECT_DOUBLE_EQ(c.robot.egm.max_tracking_error_mm, 30.0);

  EXPECT_EQ(c.sync.source, SyncSource::robot);
  EXPECT_DOUBLE_EQ(c.sync.timeout_s, 0.1);
  EXPECT_EQ(c.sync.gpio.chip, "/dev/gpiochip2");
  EXPECT_EQ(c.sync.gpio.line, 17u);
  EXPECT_DOUBLE_EQ(c.sync.gpio.min_interval_s, 0.002);

  EXPECT_EQ(c.telemetry.csv_path, "/tmp/run.csv");
  EXPECT_EQ(c.telemetry.queue_capacity, 1024u);
  EXPECT_EQ(c.telemetry.log_level, "debug");
  EXPECT_DOUBLE_EQ(c.telemetry.rotate_size_mb, 0.5);
  EXPECT_EQ(c.telemetry.keep_files, 3);
  EXPECT_FALSE(c.telemetry.rotate_at_start);
  EXPECT_TRUE(c.hmi.enabled);
  EXPECT_EQ(c.hmi.address, "::1");
  EXPECT_EQ(c.hmi.port, 9090);
  EXPECT_EQ(c.hmi.token_file, "/etc/contourd/hmi.token");
  EXPECT_EQ(c.hmi.allowed_hosts, (std::vector<std::string>{"cell-pc", "::1"}));
  EXPECT_EQ(c.hmi.tls_cert_file, "/etc/contourd/hmi.crt");
  EXPECT_EQ(c.hmi.tls_key_file, "/etc/contourd/hmi.key");

  EXPECT_DOUBLE_EQ(c.safety.max_step_mm, 5.0);
  EXPECT_DOUBLE_EQ(c.safety.max_rotation_step_deg, 1.5);
  EXPECT_EQ(c.safety.workspace_x_mm, (std::array<double, 2>{-500.0, 400.0}));
  EXPECT_EQ(c.safety.workspace_y_mm, (std::array<double, 2>{-300.0, 200.0}));
  EXPECT_EQ(c.safety.workspace_z_mm, (std::array<double, 2>{-100.0, 50.0}));
  EXPECT_EQ(c.safety.elapsed_clock, safety::ElapsedClock::robot);

  EXPECT_FALSE(c.realtime.sched_fifo);
  EXPECT_EQ(c.realtime.priority, 60);
  EXPECT_FALSE(c.realtime.lock_memory);
  EXPECT_EQ(c.realtime.cpu, 1);
  EXPECT_EQ(c.realtime.helper_cpus, (std::vector<int>{0, 2}));
  EXPECT_EQ(c.realtime.cpu_dma_latency_us, 20);

  EXPECT_EQ(c.service.lock_file, "/tmp/contourd-test.lock");

  EXPECT_EQ(c.test_signal.axis, TestAxis::theta_x);
  EXPECT_DOUBLE_EQ(c.test_signal.amplitude, 4.0);
  EXPECT_DOUBLE_EQ(c.test_signal.frequency_hz, 0.2);
}

TEST(ConfigLoaderValues, MinimalFileTakesTheDefaults) {
  const LoadResult r = load_string(test::minimal_yaml, "min.yaml");
  ASSERT_TRUE(r.ok()) << r.error().str();
  const Config& c = r.value();
  EXPECT_EQ(c.source_path, "min.yaml");

  // The required keys as written.
  EXPECT_DOUBLE_EQ(c.cycle.period_s, 0.15);
  EXPECT_DOUBLE_EQ(c.control.dz.P, 0.25);
  EXPECT_DOUBLE_EQ(c.control.dz.output_limit, 3.0);
  EXPECT_DOUBLE_EQ(c.control.theta_y.output_limit, 2.0);
  EXPECT_EQ(c.motion.mode, Mode::shared);
  EXPECT_DOUBLE_EQ(c.motion.v_max_mm_s, 100.0);
  EXPECT_EQ(c.sensors.theta_x.index, 1u);
  expect_point(c.sensors.theta_y.calibration[0], 0.0, -30.0);
  EXPECT_EQ(c.robot.host, "127.0.0.1");
  EXPECT_EQ(c.sync.source, SyncSource::timer);

  // Everything else: the defaults of config.hpp / params.hpp, spelled out.
  EXPECT_DOUBLE_EQ(c.cycle.sync_delay_s, 0.010);
  EXPECT_EQ(c.cycle.overrun_fault_streak, 5);
  EXPECT_DOUBLE_EQ(c.control.dz.setpoint, 0.0);
  EXPECT_DOUBLE_EQ(c.control.dz.derivative_filter_s, 0.0);
  EXPECT_DOUBLE_EQ(c.control.dz.integral_limit, 0.0);
  EXPECT_EQ(c.control.theta_x.anti_windup, AntiWindup::conditional_integration);
  EXPECT_DOUBLE_EQ(c.control.theta_x.tracking_time_s, 1.0);
  EXPECT_DOUBLE_EQ(c.motion.dz_max_mm, 10.0);
  EXPECT_DOUBLE_EQ(c.motion.theta_x_max_deg, 20.0);
  EXPECT_DOUBLE_EQ(c.motion.joystick_deadzone, 0.05);
  EXPECT_DOUBLE_EQ(c.motion.traded_take_over_below, 0.3);
  EXPECT_DOUBLE_EQ(c.motion.traded_hand_back_above, 0.7);
  EXPECT_DOUBLE_EQ(c.motion.programmed_direction_deg, 0.0);
  EXPECT_DOUBLE_EQ(c.motion.programmed_speed_mm_s, 75.0);
  EXPECT_EQ(c.joystick.source, io::JoystickSource::sdl);
  EXPECT_EQ(c.joystick.device, "0");
  EXPECT_EQ(c.joystick.axis_x, 0);
  EXPECT_EQ(c.joystick.axis_y, 1);
  EXPECT_FALSE(c.joystick.invert_x);
  EXPECT_TRUE(c.joystick.invert_y);
  EXPECT_EQ(c.joystick.enable_button, 0);
  EXPECT_EQ(c.joystick.reset_button, 1);
  EXPECT_TRUE(c.joystick.script.empty());
  EXPECT_EQ(c.sensors.sysfs_root, "/sys/bus/iio/devices");
  EXPECT_EQ(c.sensors.device, "0");
  EXPECT_EQ(c.sensors.file_access, io::IioFileAccess::automatic);
  EXPECT_DOUBLE_EQ(c.sensors.stuck_after_s, 2.0);
  EXPECT_DOUBLE_EQ(c.sensors.dz_range_mm, 12.0);
  EXPECT_DOUBLE_EQ(c.sensors.theta_range_deg, 25.0);
  EXPECT_DOUBLE_EQ(c.sensors.dz.min_mV, 0.0);
  EXPECT_DOUBLE_EQ(c.sensors.dz.max_mV, 3300.0);
  EXPECT_EQ(c.robot.port, 11020);
  EXPECT_DOUBLE_EQ(c.robot.connect_timeout_s, 1.0);
  EXPECT_DOUBLE_EQ(c.robot.reconnect_backoff_max_s, 2.0);
  EXPECT_DOUBLE_EQ(c.robot.io_timeout_s, 0.002);
  EXPECT_EQ(c.robot.max_commands_behind, 3);
  EXPECT_EQ(c.robot.interface, RobotInterface::socket);
  EXPECT_EQ(c.robot.egm.port, 6510);
  EXPECT_DOUBLE_EQ(c.robot.egm.timeout_s, 0.1);
  EXPECT_EQ(c.robot.egm.max_seqno_gap, 5u);
  EXPECT_DOUBLE_EQ(c.robot.egm.max_tracking_error_mm, 50.0);
  EXPECT_DOUBLE_EQ(c.sync.timeout_s, 0.5);
  EXPECT_EQ(c.sync.gpio.chip, "gpiochip0");
  EXPECT_EQ(c.sync.gpio.line, 0u);
  EXPECT_DOUBLE_EQ(c.sync.gpio.min_interval_s, 0.005);  // the module's edges are 15 ms apart
  EXPECT_EQ(c.telemetry.csv_path, "contourd.csv");
  EXPECT_EQ(c.telemetry.queue_capacity, 4096u);
  EXPECT_EQ(c.telemetry.log_level, "info");
  EXPECT_DOUBLE_EQ(c.telemetry.rotate_size_mb, 100.0);
  EXPECT_EQ(c.telemetry.keep_files, 10);
  EXPECT_TRUE(c.telemetry.rotate_at_start);
  EXPECT_EQ(c.hmi, HmiConfig{});  // on, 127.0.0.1:8080, read-only
  EXPECT_DOUBLE_EQ(c.safety.max_step_mm, 20.0);
  EXPECT_DOUBLE_EQ(c.safety.max_rotation_step_deg, 3.0);
  EXPECT_EQ(c.safety.workspace_x_mm, (std::array<double, 2>{-460.0, 460.0}));
  EXPECT_EQ(c.safety.workspace_y_mm, (std::array<double, 2>{-125.0, 125.0}));
  EXPECT_EQ(c.safety.workspace_z_mm, (std::array<double, 2>{-100.0, 100.0}));
  EXPECT_EQ(c.safety.elapsed_clock, safety::ElapsedClock::pc_and_robot);
  EXPECT_TRUE(c.realtime.sched_fifo);
  EXPECT_EQ(c.realtime.priority, 80);
  EXPECT_TRUE(c.realtime.lock_memory);
  EXPECT_EQ(c.realtime.cpu, -1);
  EXPECT_TRUE(c.realtime.helper_cpus.empty());
  EXPECT_EQ(c.realtime.cpu_dma_latency_us, -1);
  EXPECT_EQ(c.service.lock_file, "/run/contourd/contourd.lock");
  EXPECT_EQ(c.test_signal.axis, TestAxis::none);
  EXPECT_DOUBLE_EQ(c.test_signal.frequency_hz, 0.1);
}

TEST(ConfigLoaderValues, ValueSpellings) {
  // Integers and numbers with a sign, exponents, YAML's capitalised booleans, an empty CSV path,
  // a device given by name, and an empty script while the source is sdl are all fine.
  const LoadResult r =
      load_string(test::minimal_plus("realtime: {sched_fifo: False, cpu: +1}\n"
                                     "safety: {max_step_mm: 1.5e1}\n"
                                     "telemetry: {csv_path: \"\"}\n"
                                     "joystick: {device: \"Extreme 3D\", script: []}\n"),
                  "t.yaml");
  ASSERT_TRUE(r.ok()) << r.error().str();
  EXPECT_FALSE(r.value().realtime.sched_fifo);
  EXPECT_EQ(r.value().realtime.cpu, 1);
  EXPECT_DOUBLE_EQ(r.value().safety.max_step_mm, 15.0);
  EXPECT_EQ(r.value().telemetry.csv_path, "");
  EXPECT_EQ(r.value().joystick.device, "Extreme 3D");
}

TEST(ConfigLoaderValues, TelemetryRotationAndLockFile) {
  // Tiny limits (the rotation tests use them), no rotated files kept, and no lock.
  const Config c = load_ok_text(
      test::minimal_plus("telemetry: {rotate_size_mb: 0.01, keep_files: 0, rotate_at_start: "
                         "false}\n"
                         "service: {lock_file: \"\"}\n"));
  EXPECT_DOUBLE_EQ(c.telemetry.rotate_size_mb, 0.01);
  EXPECT_EQ(c.telemetry.keep_files, 0);
  EXPECT_FALSE(c.telemetry.rotate_at_start);
  EXPECT_EQ(c.service.lock_file, "");
  // The bounds are allowed.
  const Config most =
      load_ok_text(test::minimal_plus("telemetry: {rotate_size_mb: 1000000, keep_files: 10000}\n"
                                      "service: {lock_file: /var/lock/c.lock}\n"));
  EXPECT_DOUBLE_EQ(most.telemetry.rotate_size_mb, 1e6);
  EXPECT_EQ(most.telemetry.keep_files, 10000);
  EXPECT_EQ(most.service.lock_file, "/var/lock/c.lock");
}

TEST(ConfigLoaderValues, HmiListen) {
  const auto listen = [](const std::string& value) {
    return load_ok_text(test::minimal_plus("hmi:\n  listen: " + value + "\n")).hmi;
  };
  const HmiConfig off = listen("\"\"");
  EXPECT_FALSE(off.enabled);
  const HmiConfig any = listen("0.0.0.0:0");
  EXPECT_TRUE(any.enabled);
  EXPECT_EQ(any.address, "0.0.0.0");
  EXPECT_EQ(any.port, 0);
  EXPECT_EQ(listen("localhost:8081").address, "127.0.0.1");
  EXPECT_EQ(listen("localhost:8081").port, 8081);
  EXPECT_EQ(listen("\"[fe80::1]:80\"").address, "fe80::1");
}

}  // namespace
}  // namespace contourd::config
