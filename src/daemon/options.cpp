#include "options.hpp"

#include <string_view>

namespace contourd::daemon {

const char* usage_text() {
  return "usage: contourd --config FILE [--overlay FILE | --set KEY=VALUE]... [--dry-run]\n"
         "       contourd --check-config FILE [--overlay FILE | --set KEY=VALUE]...\n"
         "       contourd --print-config FILE [--overlay FILE | --set KEY=VALUE]...\n"
         "       contourd --make-token FILE\n"
         "       contourd --version | --help\n"
         "\n"
         "Supervisory controller for robotic contour following with a compliant tool: each cycle\n"
         "it waits for the robot's sync, reads the joystick and the tool's potentiometers, runs\n"
         "the control law and sends the 6-value command to the robot's RAPID program.\n"
         "\n"
         "  --config FILE        run with this configuration (see config/contourd.yaml)\n"
         "  --check-config FILE  validate FILE, print every error on stderr, and exit\n"
         "  --print-config FILE  print the configuration as merged, each value with the file\n"
         "                       (and line) or setting it came from, and exit\n"
         "  --overlay FILE       on top of FILE: its keys replace FILE's (maps merge key by\n"
         "                       key, any other value is replaced whole); several apply in order\n"
         "  --set KEY=VALUE      one key on top, e.g. --set control.dz.P=0.2 (VALUE is YAML:\n"
         "                       --set sensors.channels.dz.calibration=[[450,-8],[2850,8]])\n"
         "  --dry-run            run the whole cycle against the real devices, but send every\n"
         "                       frame with the MOTION flag cleared (the robot does not move)\n"
         "  --make-token FILE    write a new random token for the page's actions (hmi.token_file)\n"
         "                       to FILE, a new file of mode 0600, and exit\n"
         "  --version            print the version and exit\n"
         "  --help               print this text and exit\n"
         "\n"
         "Signals: SIGINT/SIGTERM stop (STOP frame, telemetry flushed, exit 0); SIGHUP reloads\n"
         "the gains from the configuration file (an invalid file keeps the running gains);\n"
         "SIGUSR1 clears a latched fault (with the joystick in neutral).\n"
         "\n"
         "Under systemd (Type=notify, $NOTIFY_SOCKET): READY=1 once the cycle ran on the first\n"
         "sync, STATUS= with the state and any latched fault, WATCHDOG=1 only while the cycle\n"
         "makes progress (WatchdogSec=), STOPPING=1 at the stop. One daemon per cell: a second\n"
         "one with the same service.lock_file refuses to start and names the one running.\n"
         "\n"
         "Exit status: 0 clean stop (or valid configuration), 2 invalid configuration,\n"
         "1 any other fatal error (a device missing, another contourd running, bad command\n"
         "line).\n";
}

util::Result<Options> parse_options(int argc, char** argv) {
  Options o;
  bool have_action = false;
  std::string error;
  auto set_action = [&](Action a) {
    if (have_action && o.action != a) {
      error =
          "choose one of --config, --check-config, --print-config, --make-token, --version, "
          "--help";
      return false;
    }
    o.action = a;
    have_action = true;
    return true;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) {
        error = std::string(arg) +
                (arg == "--set" ? " needs a KEY=VALUE argument" : " needs a FILE argument");
        return false;
      }
      out = argv[++i];
      return true;
    };
    std::string v;
    if (arg == "--config") {
      if (!set_action(Action::run) || !value(o.config.base)) return util::fail(error);
    } else if (arg == "--check-config") {
      if (!set_action(Action::check_config) || !value(o.config.base)) return util::fail(error);
    } else if (arg == "--print-config") {
      if (!set_action(Action::print_config) || !value(o.config.base)) return util::fail(error);
    } else if (arg == "--make-token") {
      if (!set_action(Action::make_token) || !value(o.token_path)) return util::fail(error);
    } else if (arg == "--overlay") {
      if (!value(v)) return util::fail(error);
      o.config.above.push_back(config::Source::file(v));
    } else if (arg == "--set") {
      if (!value(v)) return util::fail(error);
      o.config.above.push_back(config::Source::setting(v));
    } else if (arg == "--dry-run") {
      o.dry_run = true;
    } else if (arg == "--version") {
      if (!set_action(Action::version)) return util::fail(error);
    } else if (arg == "--help" || arg == "-h") {
      if (!set_action(Action::help)) return util::fail(error);
    } else {
      return util::fail("unknown argument '" + std::string(arg) + "'");
    }
  }
  if (!have_action) return util::fail("missing --config FILE");
  if (!o.config.above.empty() && o.action != Action::run && o.action != Action::check_config &&
      o.action != Action::print_config) {
    return util::fail("--overlay and --set go with --config, --check-config or --print-config");
  }
  if (o.dry_run && o.action != Action::run) return util::fail("--dry-run goes with --config");
  return o;
}

}  // namespace contourd::daemon
