// Bad input: every kind is rejected with the exact "file:line:column: key.path: message", and no
// Config is produced. Line numbers refer to minimal_yaml (minimal_config.hpp); columns are 1-based.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "contourd/config/loader.hpp"
#include "minimal_config.hpp"

namespace contourd::config {
namespace {

using test::errors_of;
using test::minimal_plus;
using test::minimal_with;

const std::string data_dir = CONTOURD_SOURCE_DIR "/tests/config/data";

TEST(ConfigErrorFormat, PositionAndKeyPathAreOptional) {
  EXPECT_EQ((ConfigError{"a.yaml", 12, 7, "control.theta_x.P", "bad"}).str(),
            "a.yaml:12:7: control.theta_x.P: bad");
  EXPECT_EQ((ConfigError{"a.yaml", 3, 1, "", "not valid YAML: x"}).str(),
            "a.yaml:3:1: not valid YAML: x");
  EXPECT_EQ((ConfigError{"a.yaml", 0, 0, "", "cannot read: Permission denied"}).str(),
            "a.yaml: cannot read: Permission denied");
}

TEST(ConfigLoaderErrors, WrongType) {
  EXPECT_EQ(errors_of(minimal_with("dz: {P: 0.25,", "dz: {P: abc,")),
            "t.yaml:4:11: control.dz.P: expected a number, got 'abc'");
  EXPECT_EQ(errors_of(minimal_with("period_s: 0.15", "period_s: \"0.15\"")),
            "t.yaml:2:13: cycle.period_s: expected a number, got the string '0.15'");
  EXPECT_EQ(errors_of(minimal_with("v_max_mm_s: 100", "v_max_mm_s: [100]")),
            "t.yaml:9:15: motion.v_max_mm_s: expected a number, got a list");
  EXPECT_EQ(errors_of(minimal_with("host: 127.0.0.1", "host: {name: x}")),
            "t.yaml:16:9: robot.host: expected a string, got a map");
  EXPECT_EQ(errors_of(minimal_with("host: 127.0.0.1", "host:")),
            "t.yaml:16:3: robot.host: expected a string, got an empty value");
  EXPECT_EQ(errors_of(minimal_with("dz: {index: 0,", "dz: {index: 1.5,")),
            "t.yaml:12:17: sensors.channels.dz.index: expected an integer, got '1.5'");
  EXPECT_EQ(errors_of(minimal_plus("realtime:\n  sched_fifo: yes\n")),
            "t.yaml:20:15: realtime.sched_fifo: expected true or false, got 'yes'");
  EXPECT_EQ(errors_of(minimal_with("cycle:\n  period_s: 0.15", "cycle: 0.15")),
            "t.yaml:1:8: cycle: expected a map, got '0.15'");
}

TEST(ConfigLoaderErrors, MissingRequiredKeyIsReportedAtItsParentMap) {
  EXPECT_EQ(errors_of(minimal_with("dz: {P: 0.25, ", "dz: {")),
            "t.yaml:4:7: control.dz.P: required key is missing");
  EXPECT_EQ(errors_of(minimal_with("theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}",
                                   "theta_y: {P: 0.25, I: 0, D: 0}")),
            "t.yaml:6:12: control.theta_y.output_limit_deg: required key is missing");
  EXPECT_EQ(errors_of(minimal_with("dz: {index: 0, calibration: [[0, -15], [3300, 15]]}",
                                   "dz: {index: 0}")),
            "t.yaml:12:9: sensors.channels.dz.calibration: required key is missing");
  EXPECT_EQ(errors_of(minimal_with("source: timer", "gpio: {line: 3}")),
            "t.yaml:18:3: sync.source: required key is missing");
  // A missing section is one error, not one per required key inside it.
  EXPECT_EQ(errors_of(minimal_with("robot:\n  host: 127.0.0.1\n", "")),
            "t.yaml:1:1: robot: required key is missing");
}

TEST(ConfigLoaderErrors, OutOfRange) {
  EXPECT_EQ(errors_of(minimal_with("period_s: 0.15", "period_s: 0")),
            "t.yaml:2:13: cycle.period_s: 0 is out of range; allowed 0.001 to 1 s");
  EXPECT_EQ(errors_of(minimal_with("period_s: 0.15", "period_s: 1.5")),
            "t.yaml:2:13: cycle.period_s: 1.5 is out of range; allowed 0.001 to 1 s");
  EXPECT_EQ(errors_of(minimal_with("v_max_mm_s: 100", "v_max_mm_s: 300")),
            "t.yaml:9:15: motion.v_max_mm_s: 300 is out of range; allowed more than 0, up to "
            "250 mm/s");
  EXPECT_EQ(errors_of(minimal_with("v_max_mm_s: 100", "v_max_mm_s: 0")),
            "t.yaml:9:15: motion.v_max_mm_s: 0 is out of range; allowed more than 0, up to "
            "250 mm/s");
  EXPECT_EQ(errors_of(minimal_with("dz: {P: 0.25,", "dz: {P: -0.1,")),
            "t.yaml:4:11: control.dz.P: -0.1 is out of range; allowed 0 or more");
  EXPECT_EQ(errors_of(minimal_with("output_limit_mm: 3", "output_limit_mm: 0")),
            "t.yaml:4:46: control.dz.output_limit_mm: 0 is out of range; allowed more than 0 mm");
  EXPECT_EQ(errors_of(minimal_plus("realtime:\n  priority: 0\n")),
            "t.yaml:20:13: realtime.priority: 0 is out of range; allowed 1 to 99");
  EXPECT_EQ(errors_of(minimal_plus("realtime:\n  priority: 100\n")),
            "t.yaml:20:13: realtime.priority: 100 is out of range; allowed 1 to 99");
  EXPECT_EQ(errors_of(minimal_with("host: 127.0.0.1", "host: 127.0.0.1\n  port: 70000")),
            "t.yaml:17:9: robot.port: 70000 is out of range; allowed 1 to 65535");
  EXPECT_EQ(errors_of(minimal_with("host: 127.0.0.1", "host: 127.0.0.1\n  port: 0")),
            "t.yaml:17:9: robot.port: 0 is out of range; allowed 1 to 65535");
  EXPECT_EQ(errors_of(minimal_with("host: 127.0.0.1", "host: 127.0.0.1\n  io_timeout_s: 0")),
            "t.yaml:17:17: robot.io_timeout_s: 0 is out of range; allowed more than 0, up to 60 s");
  EXPECT_EQ(errors_of(minimal_with("v_max_mm_s: 100", "v_max_mm_s: 100\n  joystick_deadzone: 1")),
            "t.yaml:10:22: motion.joystick_deadzone: 1 is out of range; allowed 0 up to but not "
            "including 1");
  EXPECT_EQ(errors_of(minimal_with("dz: {index: 0,", "dz: {index: 2147483648,")),
            "t.yaml:12:17: sensors.channels.dz.index: 2147483648 is out of range; allowed 0 to "
            "2147483647");
  EXPECT_EQ(errors_of(minimal_with("dz: {index: 0,", "dz: {index: 99999999999999999999,")),
            "t.yaml:12:17: sensors.channels.dz.index: 99999999999999999999 is out of range; "
            "allowed 0 to 2147483647");
}

// The bounds of the devices are their drivers' (io::max_sdl_control_index, io::max_iio_channel,
// io::max_gpio_line): what the loader accepts, the driver accepts, and the loader says where.
TEST(ConfigLoaderErrors, DeviceBoundsAreTheDriversOwn) {
  EXPECT_EQ(errors_of(minimal_plus("joystick:\n  axis_x: 256\n")),
            "t.yaml:20:11: joystick.axis_x: 256 is out of range; allowed 0 to 255");
  EXPECT_EQ(errors_of(minimal_plus("joystick:\n  reset_button: 256\n")),
            "t.yaml:20:17: joystick.reset_button: 256 is out of range; allowed 0 to 255");
  EXPECT_EQ(errors_of(minimal_with("source: timer", "source: timer\n  gpio: {line: 65535}")),
            "t.yaml:19:16: sync.gpio.line: 65535 is out of range; allowed 0 to 65534");
  const LoadResult highest =
      load_string(minimal_with("source: timer", "source: timer\n  gpio: {line: 65534}") +
                      "joystick:\n  axis_x: 255\n  axis_y: 254\n  enable_button: 255\n"
                      "  reset_button: 254\n",
                  "t.yaml");
  ASSERT_TRUE(highest.ok()) << highest.error().str();
  EXPECT_EQ(highest.value().joystick.axis_x, 255);
  EXPECT_EQ(highest.value().joystick.enable_button, 255);
  EXPECT_EQ(highest.value().sync.gpio.line, 65534u);
  const LoadResult channel =
      load_string(minimal_with("dz: {index: 0,", "dz: {index: 2147483647,"), "t.yaml");
  ASSERT_TRUE(channel.ok()) << channel.error().str();
  EXPECT_EQ(channel.value().sensors.dz.index, 2147483647u);
}

TEST(ConfigLoaderErrors, NonFiniteNumber) {
  EXPECT_EQ(errors_of(minimal_with("v_max_mm_s: 100", "v_max_mm_s: .nan")),
            "t.yaml:9:15: motion.v_max_mm_s: .nan is not a finite number");
  EXPECT_EQ(errors_of(minimal_with("dz: {P: 0.25,", "dz: {P: .inf,")),
            "t.yaml:4:11: control.dz.P: .inf is not a finite number");
  EXPECT_EQ(errors_of(minimal_with("period_s: 0.15", "period_s: -.Inf")),
            "t.yaml:2:13: cycle.period_s: -.Inf is not a finite number");
  EXPECT_EQ(errors_of(minimal_with("period_s: 0.15", "period_s: 1e999")),
            "t.yaml:2:13: cycle.period_s: 1e999 is not a finite number");
  // Not YAML's spelling of infinity: plain text.
  EXPECT_EQ(errors_of(minimal_with("period_s: 0.15", "period_s: nan")),
            "t.yaml:2:13: cycle.period_s: expected a number, got 'nan'");
}

TEST(ConfigLoaderErrors, UnknownKeyListsTheAllowedKeys) {
  // Kp instead of P: the typo is named, and P is then missing.
  EXPECT_EQ(errors_of(minimal_with("theta_x: {P:", "theta_x: {Kp:")),
            "t.yaml:5:12: control.theta_x.P: required key is missing\n"
            "t.yaml:5:13: control.theta_x.Kp: unknown key; allowed keys: P, I, D, setpoint_deg, "
            "derivative_filter_s, integral_limit_deg, output_limit_deg, anti_windup, "
            "tracking_time_s");
  EXPECT_EQ(errors_of(minimal_plus("sensor: {}\n")),
            "t.yaml:19:1: sensor: unknown key; allowed keys: cycle, control, motion, joystick, "
            "sensors, robot, sync, telemetry, hmi, safety, realtime, service, test_signal");
}

TEST(ConfigLoaderErrors, EveryMapRejectsUnknownKeys) {
  // One stray key `zz` in each of the 27 maps of a file that is otherwise complete and valid:
  // after every line that opens a map ("name:" alone), a `zz: 1` one level deeper.
  std::ifstream in(data_dir + "/all_keys.yaml");
  ASSERT_TRUE(in.good());
  std::string text = "zz: 1\n";
  for (std::string line; std::getline(in, line);) {
    text += line + "\n";
    const std::size_t indent = line.find_first_not_of(' ');
    if (!line.empty() && line.back() == ':' && line[indent] != '#')
      text += std::string(indent + 2, ' ') + "zz: 1\n";
  }
  const LoadResult bad = load_string(text, "t.yaml");
  EXPECT_FALSE(bad.ok());
  std::vector<std::string> paths;
  for (const ConfigError& e : bad.error().all) {
    EXPECT_EQ(e.message.rfind("unknown key; allowed keys: ", 0), 0u) << e.str();
    paths.push_back(e.key_path);
  }
  const std::vector<std::string> expected{
      "zz",
      "cycle.zz",
      "control.zz",
      "control.dz.zz",
      "control.theta_x.zz",
      "control.theta_y.zz",
      "control.prediction.zz",
      "motion.zz",
      "motion.traded.zz",
      "motion.programmed.zz",
      "joystick.zz",
      "sensors.zz",
      "sensors.channels.zz",
      "sensors.channels.dz.zz",
      "sensors.channels.theta_x.zz",
      "sensors.channels.theta_y.zz",
      "robot.zz",
      "robot.egm.zz",
      "sync.zz",
      "sync.gpio.zz",
      "telemetry.zz",
      "hmi.zz",
      "hmi.tls.zz",
      "safety.zz",
      "realtime.zz",
      "service.zz",
      "test_signal.zz",
  };
  EXPECT_EQ(paths, expected);
  EXPECT_EQ(bad.error().all[8].str(),
            "t.yaml:75:5: motion.traded.zz: unknown key; allowed keys: take_over_below, "
            "hand_back_above");
}

TEST(ConfigLoaderErrors, BadEnum) {
  EXPECT_EQ(errors_of(minimal_with("mode: shared", "mode: share")),
            "t.yaml:8:9: motion.mode: 'share' is not allowed; allowed: shared, traded, "
            "programmed, manual");
  EXPECT_EQ(errors_of(minimal_with("mode: shared", "mode: [shared]")),
            "t.yaml:8:9: motion.mode: expected one of shared, traded, programmed, manual, got a "
            "list");
  EXPECT_EQ(errors_of(minimal_with("source: timer", "source: gpoi")),
            "t.yaml:18:11: sync.source: 'gpoi' is not allowed; allowed: gpio, robot, timer");
  EXPECT_EQ(
      errors_of(minimal_with("output_limit_mm: 3}", "output_limit_mm: 3, anti_windup: clamp}")),
      "t.yaml:4:62: control.dz.anti_windup: 'clamp' is not allowed; allowed: none, "
      "conditional_integration, back_calculation");
  EXPECT_EQ(errors_of(minimal_plus("telemetry:\n  log_level: verbose\n")),
            "t.yaml:20:14: telemetry.log_level: 'verbose' is not allowed; allowed: trace, debug, "
            "info, warn, error");
  EXPECT_EQ(errors_of(minimal_with("host: 127.0.0.1", "host: 127.0.0.1\n  interface: tcp")),
            "t.yaml:17:14: robot.interface: 'tcp' is not allowed; allowed: socket, egm");
  EXPECT_EQ(
      errors_of(minimal_with("host: 127.0.0.1", "host: 127.0.0.1\n  egm: {port: 0, timeout_s: 0}")),
      "t.yaml:17:15: robot.egm.port: 0 is out of range; allowed 1 to 65535\n"
      "t.yaml:17:29: robot.egm.timeout_s: 0 is out of range; allowed more than 0, up to "
      "60 s");
  EXPECT_EQ(errors_of(minimal_plus("joystick:\n  source: hid\n")),
            "t.yaml:20:11: joystick.source: 'hid' is not allowed; allowed: sdl, script");
}

TEST(ConfigLoaderErrors, NotYaml) {
  // yaml-cpp's own message and position: the tab that starts line 3.
  const std::string path = data_dir + "/not_yaml.yaml";
  const LoadResult r = load_file(path);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error().str(),
            path + ":3:1: not valid YAML: illegal tab when looking for indentation");

  EXPECT_EQ(errors_of("cycle:\n  period_s: [0.15\nrobot:\n  host: x\n"),
            "t.yaml:3:6: not valid YAML: end of sequence flow not found");
  // A stray comma: yaml-cpp 0.7's LoadAll would loop forever on it (jbeder/yaml-cpp#1040).
  EXPECT_EQ(errors_of(",: 1\n"), "t.yaml:1:1: not valid YAML: unexpected ','");
  EXPECT_EQ(errors_of("\n  ,\n"), "t.yaml:2:3: not valid YAML: unexpected ','");
  EXPECT_EQ(errors_of(std::string(5000, '[')), "t.yaml:1:1: not valid YAML: nested too deeply");
}

TEST(ConfigLoaderErrors, UnreadablePath) {
  const LoadResult missing = load_file("/nonexistent/contourd.yaml");
  EXPECT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().str(),
            "/nonexistent/contourd.yaml: cannot read: No such file or directory");

  const LoadResult directory = load_file(data_dir);
  EXPECT_FALSE(directory.ok());
  EXPECT_EQ(directory.error().str(), data_dir + ": cannot read: Is a directory");
}

TEST(ConfigLoaderErrors, TopLevelIsNotAMapOfSections) {
  EXPECT_EQ(errors_of("- cycle\n- control\n"),
            "t.yaml:1:1: expected a map of sections (cycle, control, motion, ...), got a list");
  EXPECT_EQ(errors_of("hello\n"),
            "t.yaml:1:1: expected a map of sections (cycle, control, motion, ...), got 'hello'");
  EXPECT_EQ(errors_of(""),
            "t.yaml:1:1: expected a map of sections (cycle, control, motion, ...), got an empty "
            "document");
  EXPECT_EQ(errors_of("# only a comment\n"),
            "t.yaml:1:1: expected a map of sections (cycle, control, motion, ...), got an empty "
            "document");
  EXPECT_EQ(errors_of(minimal_plus("---\nfoo: 1\n")),
            "t.yaml:19:1: expected one YAML document, found a second one starting here");
}

TEST(ConfigLoaderErrors, DuplicateKey) {
  EXPECT_EQ(errors_of(minimal_with("period_s: 0.15", "period_s: 0.15\n  period_s: 0.2")),
            "t.yaml:3:3: cycle.period_s: duplicate key; first given at line 2");
}

TEST(ConfigLoaderErrors, SeveralErrorsAreReportedTogetherInFileOrder) {
  const std::string path = data_dir + "/several_errors.yaml";
  const LoadResult r = load_file(path);
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.error().all.size(), 9u) << r.error().str();
  const std::string p = path + ":";
  EXPECT_EQ(r.error().str(),
            p + "4:17: cycle.sync_delay_s: expected a number, got 'abc'\n" + p +
                "7:12: control.theta_x.P: required key is missing\n" + p +
                "7:13: control.theta_x.Kp: unknown key; allowed keys: P, I, D, setpoint_deg, "
                "derivative_filter_s, integral_limit_deg, output_limit_deg, anti_windup, "
                "tracking_time_s\n" +
                p +
                "10:9: motion.mode: 'share' is not allowed; allowed: shared, traded, programmed, "
                "manual\n" +
                p + "11:15: motion.v_max_mm_s: .nan is not a finite number\n" + p +
                "15:22: sensors.channels.theta_x.index: 0 is already used by "
                "sensors.channels.dz.index; each channel needs its own index\n" +
                p + "19:9: robot.port: 0 is out of range; allowed 1 to 65535\n" + p +
                "21:3: sync.source: required key is missing\n" + p +
                "21:14: sync.timeout_s: 0.1 must be greater than cycle.period_s (0.15)");
  EXPECT_EQ(r.error().all[1].file, path);
  EXPECT_EQ(r.error().all[1].line, 7);
  EXPECT_EQ(r.error().all[1].column, 12);
  EXPECT_EQ(r.error().all[1].key_path, "control.theta_x.P");
  EXPECT_EQ(r.error().all[1].message, "required key is missing");
}

TEST(ConfigLoaderErrors, CrossFieldTiming) {
  EXPECT_EQ(errors_of(minimal_with("period_s: 0.15", "period_s: 0.15\n  sync_delay_s: 0.2")),
            "t.yaml:3:17: cycle.sync_delay_s: 0.2 must be less than cycle.period_s (0.15)");
  EXPECT_EQ(errors_of(minimal_with("period_s: 0.15", "period_s: 0.15\n  sync_delay_s: 0.15")),
            "t.yaml:3:17: cycle.sync_delay_s: 0.15 must be less than cycle.period_s (0.15)");
  // A default that does not fit is named as such, at the map where the key would go.
  EXPECT_EQ(errors_of(minimal_with("period_s: 0.15", "period_s: 0.004")),
            "t.yaml:2:3: cycle.sync_delay_s: 0.01 (the default) must be less than cycle.period_s "
            "(0.004)");
  EXPECT_EQ(errors_of(minimal_with("source: timer", "source: timer\n  timeout_s: 0.1")),
            "t.yaml:19:14: sync.timeout_s: 0.1 must be greater than cycle.period_s (0.15)");
  EXPECT_EQ(errors_of(minimal_with("source: timer", "source: gpio\n  gpio: {min_interval_s: 0.2}")),
            "t.yaml:19:26: sync.gpio.min_interval_s: 0.2 must be less than cycle.period_s (0.15)");
  // Another sync source reads no edges: the line's interval is not held to the cycle then.
  EXPECT_TRUE(
      load_string(minimal_with("source: timer", "source: timer\n  gpio: {min_interval_s: 0.2}"),
                  "t.yaml")
          .ok());
}

TEST(ConfigLoaderErrors, CrossFieldMotion) {
  EXPECT_EQ(errors_of(minimal_with(
                "v_max_mm_s: 100",
                "v_max_mm_s: 100\n  traded: {take_over_below: 0.8, hand_back_above: 0.6}")),
            "t.yaml:10:29: motion.traded.take_over_below: 0.8 must be less than "
            "motion.traded.hand_back_above (0.6)");
  EXPECT_EQ(errors_of(minimal_with("v_max_mm_s: 100",
                                   "v_max_mm_s: 100\n  traded: {take_over_below: 0.9}")),
            "t.yaml:10:29: motion.traded.take_over_below: 0.9 must be less than "
            "motion.traded.hand_back_above (0.7, the default)");
  EXPECT_EQ(errors_of(minimal_with("v_max_mm_s: 100",
                                   "v_max_mm_s: 100\n  programmed: {speed_mm_s: 120}")),
            "t.yaml:10:28: motion.programmed.speed_mm_s: 120 must not exceed motion.v_max_mm_s "
            "(100)");
  EXPECT_EQ(errors_of(minimal_with("v_max_mm_s: 100", "v_max_mm_s: 50")),
            "t.yaml:8:3: motion.programmed.speed_mm_s: 75 (the default) must not exceed "
            "motion.v_max_mm_s (50)");
}

TEST(ConfigLoaderErrors, CrossFieldControl) {
  EXPECT_EQ(errors_of(minimal_with("dz: {P: 0.25, I: 0,", "dz: {P: 0.25, I: 0.05,")),
            "t.yaml:4:7: control.dz.integral_limit_mm: 0 (the default) clamps the integral term "
            "to zero while control.dz.I is 0.05; set a limit above 0, or I: 0");
  EXPECT_EQ(errors_of(minimal_with("theta_x: {P: 0.25,", "theta_x: {setpoint_deg: 30, P: 0.25,")),
            "t.yaml:5:27: control.theta_x.setpoint_deg: 30 is beyond sensors.theta_range_deg (25, "
            "the default); allowed more than -25 and less than 25 deg");
}

TEST(ConfigLoaderErrors, CrossFieldPrediction) {
  const std::string socket =
      minimal_with("  theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n",
                   "  theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n"
                   "  prediction: {enabled: true, window_min_mm: 90, window_mm: 80}\n");
  EXPECT_EQ(errors_of(socket),
            "t.yaml:7:46: control.prediction.window_min_mm: 90 must not exceed "
            "control.prediction.window_mm (80)");
  const std::string scales = minimal_with("  theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n",
                                          "  theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n"
                                          "  prediction: {measured_free_scale: 2.5}\n");
  EXPECT_EQ(errors_of(scales),
            "t.yaml:7:37: control.prediction.measured_free_scale: 2.5 must be less than "
            "control.prediction.measured_stop_scale (2.3, the default)");
  const std::string turn =
      minimal_with("  theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n",
                   "  theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n"
                   "  prediction: {max_turn_deg: 11, tool_joint_range_deg: 12}\n");
  EXPECT_EQ(errors_of(turn),
            "t.yaml:7:30: control.prediction.max_turn_deg: 11 must not exceed the joints' range "
            "short of their end stops, (1 - end_stop_margin) x tool_joint_range_deg = 10.2 deg");
}

TEST(ConfigLoaderErrors, TheRobotsClockAloneNeedsTheRobotsSyncs) {
  // minimal_yaml's sync is the PC's timer: no robot clock comes with it.
  const std::string e = errors_of(minimal_plus("safety:\n  elapsed_clock: robot\n"));
  EXPECT_EQ(e,
            "t.yaml:20:18: safety.elapsed_clock: robot needs sync.source: robot (the robot's "
            "clock comes with its syncs); with another sync source use pc_and_robot");
  EXPECT_NE(errors_of(minimal_plus("safety:\n  elapsed_clock: wall\n"))
                .find("allowed: pc_and_robot, robot"),
            std::string::npos);
}

TEST(ConfigLoaderErrors, TheEgmListenAddressIsANumericAddress) {
  const std::string e =
      errors_of(minimal_with("host: 127.0.0.1", "host: 127.0.0.1\n  egm: {listen_address: eth0}"));
  EXPECT_EQ(e.rfind("t.yaml:17:25: robot.egm.listen_address: 'eth0' is no numeric IPv4 or IPv6 "
                    "address",
                    0),
            0u)
      << e;
}

TEST(ConfigLoaderErrors, AllowedHostsAreHostNames) {
  const std::string e = errors_of(minimal_plus("hmi:\n  allowed_hosts: [cell-pc, \"a b\"]\n"));
  EXPECT_EQ(e.rfind("t.yaml:20:28: hmi.allowed_hosts[1]: 'a b' is no host name; allowed: a list "
                    "of host names",
                    0),
            0u)
      << e;
  EXPECT_NE(errors_of(minimal_plus("hmi:\n  allowed_hosts: cell-pc\n")).find("expected a list"),
            std::string::npos);
}

TEST(ConfigLoaderErrors, HmiTlsNeedsBothFiles) {
  const std::string e = errors_of(minimal_plus("hmi:\n  tls:\n    cert_file: /etc/c.crt\n"));
  EXPECT_NE(e.find("hmi.tls.cert_file: hmi.tls.key_file is missing; allowed: both cert_file and "
                   "key_file (HTTPS), or neither (plain HTTP)"),
            std::string::npos)
      << e;
  const LoadResult both = load_string(
      minimal_plus("hmi:\n  tls:\n    cert_file: /a.crt\n    key_file: /a.key\n"), "t.yaml");
  ASSERT_TRUE(both.ok()) << both.error().str();
  EXPECT_EQ(both.value().hmi.tls_key_file, "/a.key");
}

TEST(ConfigLoaderErrors, PredictionLagSourceIsOneOfTwo) {
  const std::string bad = minimal_with("  theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n",
                                       "  theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n"
                                       "  prediction: {lag_source: echo}\n");
  const std::string e = errors_of(bad);
  EXPECT_EQ(e.rfind("t.yaml:7:28: control.prediction.lag_source: ", 0), 0u) << e;
  EXPECT_NE(e.find("robot, configured"), std::string::npos) << e;
  const std::string servo = minimal_with(
      "  theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n",
      "  theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n  prediction: {servo_lag_s: 2}\n");
  EXPECT_EQ(errors_of(servo).rfind("t.yaml:7:29: control.prediction.servo_lag_s: 2 ", 0), 0u)
      << errors_of(servo);
}

TEST(ConfigLoaderErrors, FileTextInMessagesIsEscapedAndCutWhole) {
  // A value cannot put a newline or a terminal escape into the log line.
  EXPECT_EQ(errors_of(minimal_with("mode: shared", "mode: \"sh\\nared\\e[31m\"")),
            "t.yaml:8:9: motion.mode: 'sh\\nared\\x1b[31m' is not allowed; allowed: shared, "
            "traded, programmed, manual");
  // A long value is cut at a character boundary, never inside a UTF-8 sequence.
  const std::string cut = errors_of(
      minimal_with("mode: shared", "mode: \"" + std::string(36, 'a') + "\u00e9\u00e9\u00e9\""));
  EXPECT_NE(cut.find("'" + std::string(36, 'a') + "...'"), std::string::npos) << cut;
}

TEST(ConfigLoaderErrors, TestSignal) {
  EXPECT_EQ(errors_of(minimal_plus("test_signal:\n  axis: dz\n  amplitude: 12\n")),
            "t.yaml:21:14: test_signal.amplitude: 12 around the set point 0 reaches "
            "sensors.dz_range_mm (12, the default); allowed |set point| + amplitude less than 12 "
            "mm");
  EXPECT_EQ(errors_of(minimal_plus("test_signal:\n  axis: z\n")),
            "t.yaml:20:9: test_signal.axis: 'z' is not allowed; allowed: none, dz, theta_x, "
            "theta_y");
  EXPECT_EQ(errors_of(minimal_plus("test_signal:\n  frequency_hz: 0\n")),
            "t.yaml:20:17: test_signal.frequency_hz: 0 is out of range; allowed 0.01 to 10 Hz");
}

TEST(ConfigLoaderErrors, CrossFieldJoystickAxesAndButtons) {
  EXPECT_EQ(errors_of(minimal_plus("joystick:\n  axis_x: 1\n")),
            "t.yaml:20:3: joystick.axis_y: 1 (the default) is the same as joystick.axis_x; the two "
            "axes must differ");
  EXPECT_EQ(errors_of(minimal_plus("joystick:\n  enable_button: 2\n  reset_button: 2\n")),
            "t.yaml:21:17: joystick.reset_button: 2 is the same as joystick.enable_button; the two "
            "buttons must differ");
}

TEST(ConfigLoaderErrors, CrossFieldSafetyBox) {
  EXPECT_EQ(errors_of(minimal_plus("safety:\n  workspace_x_mm: [100, -100]\n")),
            "t.yaml:20:19: safety.workspace_x_mm: min 100 must be less than max -100");
  EXPECT_EQ(errors_of(minimal_plus("safety:\n  workspace_y_mm: [5, 5]\n")),
            "t.yaml:20:19: safety.workspace_y_mm: min 5 must be less than max 5");
  EXPECT_EQ(errors_of(minimal_plus("safety:\n  workspace_z_mm: [10, 20]\n")),
            "t.yaml:20:19: safety.workspace_z_mm: [10, 20] does not contain 0, the start pose; "
            "min must be 0 or less and max 0 or more");
  EXPECT_EQ(errors_of(minimal_plus("safety:\n  workspace_z_mm: [-10]\n")),
            "t.yaml:20:19: safety.workspace_z_mm: expected [min, max] in mm, got a list of 1 "
            "value");
  EXPECT_EQ(errors_of(minimal_plus("safety:\n  workspace_z_mm: [-10, x]\n")),
            "t.yaml:20:25: safety.workspace_z_mm[1]: expected a number, got 'x'");
}

TEST(ConfigLoaderErrors, CrossFieldSensorChannel) {
  EXPECT_EQ(errors_of(minimal_with(
                "dz: {index: 0, calibration: [[0, -15], [3300, 15]]}",
                "dz: {index: 0, calibration: [[0, -15], [3300, 15]], min_mV: 3000, max_mV: 200}")),
            "t.yaml:12:79: sensors.channels.dz.max_mV: 200 must be greater than "
            "sensors.channels.dz.min_mV (3000)");
  EXPECT_EQ(errors_of(minimal_with("[[0, -15], [3300, 15]]", "[[1000, -15], [1000, 15]]")),
            "t.yaml:12:33: sensors.channels.dz.calibration: both points are at 1000 mV; the two "
            "mV values must differ");
  EXPECT_EQ(errors_of(minimal_with("[[0, -15], [3300, 15]]", "[[0, 5], [3300, 5]]")),
            "t.yaml:12:33: sensors.channels.dz.calibration: both points give 5 mm; every reading "
            "would map to the same value");
  EXPECT_EQ(errors_of(minimal_with("[[0, -15], [3300, 15]]", "[[0, -15]]")),
            "t.yaml:12:33: sensors.channels.dz.calibration: expected two points [[mV, value], "
            "[mV, value]], got a list of 1 point");
  EXPECT_EQ(errors_of(minimal_with("[[0, -15], [3300, 15]]", "[[0, -15, 1], [3300, 15]]")),
            "t.yaml:12:34: sensors.channels.dz.calibration[0]: expected [mV, value], got a list "
            "of 3 values");
  EXPECT_EQ(errors_of(minimal_with("[[0, -15], [3300, 15]]", "[[0, abc], [3300, 15]]")),
            "t.yaml:12:38: sensors.channels.dz.calibration[0].value: expected a number, got "
            "'abc'");
}

TEST(ConfigLoaderErrors, DuplicateChannelIndex) {
  EXPECT_EQ(errors_of(minimal_with("theta_y: {index: 2", "theta_y: {index: 0")),
            "t.yaml:14:22: sensors.channels.theta_y.index: 0 is already used by "
            "sensors.channels.dz.index; each channel needs its own index");
  EXPECT_EQ(errors_of(minimal_with("theta_y: {index: 2", "theta_y: {index: 1")),
            "t.yaml:14:22: sensors.channels.theta_y.index: 1 is already used by "
            "sensors.channels.theta_x.index; each channel needs its own index");
}

TEST(ConfigLoaderErrors, JoystickScript) {
  EXPECT_EQ(errors_of(minimal_plus("joystick:\n  source: script\n")),
            "t.yaml:20:3: joystick.script: required when joystick.source is script");
  EXPECT_EQ(errors_of(minimal_plus("joystick:\n  source: script\n  script: []\n")),
            "t.yaml:21:11: joystick.script: must not be empty when joystick.source is script");
  EXPECT_EQ(errors_of(minimal_plus("joystick:\n  source: script\n  script: 5\n")),
            "t.yaml:21:11: joystick.script: expected a list of [t_s, jx, jy, enable] points, got "
            "'5'");
  EXPECT_EQ(errors_of(minimal_plus("joystick:\n"                // 19
                                   "  source: script\n"         // 20
                                   "  script:\n"                // 21
                                   "    - [0, 0, 0, false]\n"   // 22
                                   "    - [1, 1.5, 0, true]\n"  // 23
                                   "    - [1, 0, 0, 2]\n"       // 24
                                   "    - [2, 0, 0]\n"          // 25
                                   "    - [-1, 0, 0, true]\n"   // 26
                                   "    - 5\n")),               // 27
            "t.yaml:23:11: joystick.script[1].jx: 1.5 is out of range; allowed -1 to 1\n"
            "t.yaml:24:8: joystick.script[2].t_s: 1 must be greater than the previous point's "
            "t_s (1); times must increase strictly\n"
            "t.yaml:24:17: joystick.script[2].enable: expected true, false, 0 or 1, got '2'\n"
            "t.yaml:25:7: joystick.script[3]: expected [t_s, jx, jy, enable], got a list of 3 "
            "values\n"
            "t.yaml:26:8: joystick.script[4].t_s: -1 is out of range; allowed 0 or more s\n"
            "t.yaml:27:7: joystick.script[5]: expected [t_s, jx, jy, enable], got '5'");
}

TEST(ConfigLoaderErrors, NeverAPartialConfig) {
  // One error anywhere, even in an optional section or a cross-field check, and no Config.
  for (const std::string& yaml :
       {minimal_plus("realtime: {cpu: -2}\n"), minimal_plus("telemetry: {queue_capacity: 8}\n"),
        minimal_with("period_s: 0.15", "period_s: 0.004"), minimal_plus("zz: 1\n"),
        std::string("cycle: [")}) {
    const LoadResult r = load_string(yaml, "t.yaml");
    EXPECT_FALSE(r.ok()) << yaml;
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.error().all.size(), 1u) << r.error().str();
  }
  // And the same file without the error does give one.
  EXPECT_TRUE(load_string(minimal_plus("realtime: {cpu: 0}\n"), "t.yaml").ok());
}

TEST(ConfigLoaderErrors, HmiListen) {
  const std::string allowed =
      "; allowed: \"\" (no HMI) or ADDRESS:PORT, e.g. 127.0.0.1:8080 (port 0: any free port)";
  EXPECT_EQ(errors_of(minimal_plus("hmi:\n  listen: 127.0.0.1\n")),
            "t.yaml:20:11: hmi.listen: '127.0.0.1': has no port" + allowed);
  EXPECT_EQ(errors_of(minimal_plus("hmi:\n  listen: 127.0.0.1:70000\n")),
            "t.yaml:20:11: hmi.listen: '127.0.0.1:70000': the port is beyond 65535" + allowed);
  EXPECT_EQ(errors_of(minimal_plus("hmi:\n  listen: cellpc:8080\n")),
            "t.yaml:20:11: hmi.listen: 'cellpc:8080': the host is not an IPv4 address or "
            "localhost (IPv6: in brackets, [::1]:8080)" +
                allowed);
  EXPECT_EQ(
      errors_of(minimal_plus("hmi:\n  listen: \"[::g]:1\"\n")),
      "t.yaml:20:11: hmi.listen: '[::g]:1': the host in brackets is not an IPv6 address" + allowed);
  EXPECT_EQ(errors_of(minimal_plus("hmi:\n  token: x\n")).rfind("t.yaml:20:3: hmi.token: ", 0), 0u)
      << errors_of(minimal_plus("hmi:\n  token: x\n"));
}

TEST(ConfigLoaderErrors, TelemetryRotation) {
  const std::string size = "t.yaml:20:19: telemetry.rotate_size_mb: ";
  const std::string size_range = " is out of range; allowed more than 0, up to 1e+06 MB";
  // No "0 = unbounded": the telemetry must not be able to fill the disk.
  EXPECT_EQ(errors_of(minimal_plus("telemetry:\n  rotate_size_mb: 0\n")), size + "0" + size_range);
  EXPECT_EQ(errors_of(minimal_plus("telemetry:\n  rotate_size_mb: -5\n")),
            size + "-5" + size_range);
  EXPECT_EQ(errors_of(minimal_plus("telemetry:\n  rotate_size_mb: 1000001\n")),
            size + "1000001" + size_range);
  EXPECT_EQ(errors_of(minimal_plus("telemetry:\n  rotate_size_mb: .inf\n")),
            size + ".inf is not a finite number");
  EXPECT_EQ(errors_of(minimal_plus("telemetry:\n  rotate_size_mb: 100MB\n")),
            size + "expected a number, got '100MB'");

  const std::string keep = "t.yaml:20:15: telemetry.keep_files: ";
  EXPECT_EQ(errors_of(minimal_plus("telemetry:\n  keep_files: -1\n")),
            keep + "-1 is out of range; allowed 0 to 10000");
  EXPECT_EQ(errors_of(minimal_plus("telemetry:\n  keep_files: 10001\n")),
            keep + "10001 is out of range; allowed 0 to 10000");
  EXPECT_EQ(errors_of(minimal_plus("telemetry:\n  keep_files: 2.5\n")),
            keep + "expected an integer, got '2.5'");

  EXPECT_EQ(errors_of(minimal_plus("telemetry:\n  rotate_at_start: 1\n")),
            "t.yaml:20:20: telemetry.rotate_at_start: expected true or false, got '1'");
}

TEST(ConfigLoaderErrors, ServiceLockFile) {
  const std::string allowed =
      "; allowed: an absolute path, e.g. /run/contourd/contourd.lock, or \"\" (no "
      "single-instance lock: tests and development only)";
  EXPECT_EQ(errors_of(minimal_plus("service:\n  lock_file: contourd.lock\n")),
            "t.yaml:20:14: service.lock_file: 'contourd.lock': not an absolute path" + allowed);
  EXPECT_EQ(
      errors_of(minimal_plus("service:\n  lock_file: ./run/contourd.lock\n")),
      "t.yaml:20:14: service.lock_file: './run/contourd.lock': not an absolute path" + allowed);
  EXPECT_EQ(
      errors_of(minimal_plus("service:\n  lock_file: /run/contourd/\n")),
      "t.yaml:20:14: service.lock_file: '/run/contourd/': names a directory, not a file" + allowed);
  EXPECT_EQ(errors_of(minimal_plus("service:\n  lock_file: [/run/a.lock]\n")),
            "t.yaml:20:14: service.lock_file: expected a string, got a list");
  EXPECT_EQ(errors_of(minimal_plus("service: /run/a.lock\n")),
            "t.yaml:19:10: service: expected a map, got '/run/a.lock'");
  EXPECT_EQ(errors_of(minimal_plus("service:\n  lock: /run/a.lock\n")),
            "t.yaml:20:3: service.lock: unknown key; allowed keys: lock_file");
}

TEST(ConfigLoaderErrors, HelperCpusStayOffTheCyclesCpu) {
  // Each CPU a number 0 to 1023, named once, never the cycle's; a list needs the cycle's CPU.
  EXPECT_EQ(errors_of(minimal_plus("realtime:\n  cpu: 1\n  helper_cpus: [0, 1024]\n")),
            "t.yaml:21:20: realtime.helper_cpus[1]: 1024 is out of range; allowed 0 to 1023");
  EXPECT_EQ(errors_of(minimal_plus("realtime:\n  cpu: 1\n  helper_cpus: [0, 2, 0]\n")),
            "t.yaml:21:23: realtime.helper_cpus[2]: CPU 0 is listed twice; name each once");
  EXPECT_EQ(errors_of(minimal_plus("realtime:\n  cpu: 1\n  helper_cpus: [0, 1]\n")),
            "t.yaml:21:20: realtime.helper_cpus[1]: CPU 1 is realtime.cpu, the cycle's own; the "
            "helper threads must stay off it (allowed: the other CPUs, 0 to 1023)");
  EXPECT_EQ(errors_of(minimal_plus("realtime:\n  helper_cpus: [0]\n")),
            "t.yaml:20:16: realtime.helper_cpus: a list needs realtime.cpu, the cycle's CPU, which "
            "is -1 (the default): without one the helper threads are not restricted; set "
            "realtime.cpu or leave this []");
  EXPECT_EQ(errors_of(minimal_plus("realtime:\n  cpu: 1\n  helper_cpus: 0\n")),
            "t.yaml:21:16: realtime.helper_cpus: expected a list, got '0'; allowed: a list of CPU "
            "numbers 0 to 1023 other than realtime.cpu, e.g. [0, 2], or [] (every CPU but "
            "realtime.cpu)");
  // A wrong cycle CPU is its own error only.
  EXPECT_EQ(errors_of(minimal_plus("realtime:\n  cpu: x\n  helper_cpus: [0]\n")),
            "t.yaml:20:8: realtime.cpu: expected an integer, got 'x'");
  // The valid forms: [] with or without a cycle CPU, and a list beside one.
  for (const char* ok : {"realtime: {helper_cpus: []}\n", "realtime: {cpu: 0, helper_cpus: []}\n",
                         "realtime: {cpu: 3, helper_cpus: [0, 1, 2, 1023]}\n"}) {
    const LoadResult r = load_string(minimal_plus(ok), "t.yaml");
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().str());
  }
}

}  // namespace
}  // namespace contourd::config
