#pragma once
// The real-time cycle, as in the paper: sync -> delay -> inputs -> faults -> decision -> control
// -> limits -> send -> telemetry, one named stage each (run_once). Owns nothing but its own
// state: the devices, the telemetry channel and the inputs from other threads (stop, reset,
// reloaded settings) are handed in. After construction nothing in run_once() allocates, locks or
// makes an unbounded system call.
#include <atomic>
#include <cstdint>
#include <memory>

#include "contourd/config/config.hpp"
#include "contourd/control/control_law.hpp"
#include "contourd/io/joystick.hpp"
#include "contourd/io/robot_link.hpp"
#include "contourd/io/sync_source.hpp"
#include "contourd/io/tool_sensors.hpp"
#include "contourd/runtime/cycle_progress.hpp"
#include "contourd/runtime/fault_monitor.hpp"
#include "contourd/runtime/predictive_mode.hpp"
#include "contourd/runtime/run_clock.hpp"
#include "contourd/runtime/state_machine.hpp"
#include "contourd/runtime/telemetry.hpp"
#include "contourd/runtime/test_signal.hpp"
#include "contourd/safety/command_limiter.hpp"
#include "contourd/util/latest_value.hpp"

namespace contourd::runtime {

/// The devices the cycle drives; owned elsewhere (the daemon's DeviceSet, or a test).
struct CycleDevices {
  io::SyncSource& sync;
  io::ToolSensors& sensors;
  io::Joystick& joystick;
  io::RobotLink& link;
};

/// What SIGHUP may change while running; the rest of the configuration needs a restart.
struct ReloadableSettings {
  control::AxisGains gains;
  control::MotionParams motion;  ///< a new mode takes effect through `ready` (stick in neutral)
};

/// Written by other threads (signal handling, the HMI), read by the cycle; all lock-free.
struct CycleInputs {
  std::atomic<bool> stop{false};
  std::atomic<bool> reset_request{false};
  std::atomic<bool> operator_stop{false};  ///< latch Fault::operator_stop at the next cycle
  util::LatestValue<ReloadableSettings> settings;
};

struct CycleStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t sync_timeouts = 0;
  std::uint64_t commands_sent = 0;
  std::uint64_t faults = 0;
};

class Cycle {
 public:
  Cycle(const config::Config& cfg, CycleDevices devices, TelemetryChannel& telemetry,
        CycleInputs& inputs, bool dry_run);

  /// Run until inputs.stop; then send a STOP frame (if the link is up). Returns the stats.
  CycleStats run();
  /// One iteration (sync wait included). For tests and for run().
  void run_once();
  /// Send a STOP frame now if connected (shutdown).
  void send_stop();

  const CycleStats& stats() const { return stats_; }
  /// Read by other threads (the systemd watchdog) while run() goes on.
  const CycleProgress& progress() const { return progress_; }
  State state() const { return machine_.state(); }
  Fault latched_fault() const { return machine_.latched(); }
  control::Mode mode() const { return control_law_.motion().mode; }

 private:
  /// Everything one cycle saw and did, stage by stage; its telemetry record at the end.
  struct Trace {
    std::uint64_t cycle = 0;
    io::SyncEvent sync;
    bool synced = false;
    util::Nanos t_sync = 0;  ///< the sync's time (now, when it timed out)
    bool link_connected = false;
    util::Nanos run_time = 0;
    util::Nanos t_wake = 0;
    util::Nanos t_read = 0;
    util::Nanos t_compute = 0;
    util::Nanos t_sent = 0;
    io::JoystickState joystick;
    io::SensorRead sensors;
    bool neutral = false;
    bool mode_changed = false;
    bool reset_requested = false;  ///< a reset request (signal, HMI, button) taken this cycle
    bool stop_requested = false;   ///< the operator's software stop taken this cycle
    Fault fault = Fault::none;
    Decision decision;
    Setpoints setpoints;
    control::ControlOutput output;
    prediction::ToolPrediction prediction;
    protocol::CommandFrame frame{};
    bool workspace_held = false;
    io::SendStatus sent = io::SendStatus::not_connected;
    bool overrun = false;
  };

  bool wait_for_sync(Trace& t);
  void observe_robot(Trace& t);
  void wait_sync_delay(Trace& t);
  void read_inputs(Trace& t);
  void apply_reloaded_settings(Trace& t);
  void decide(Trace& t);
  void compute(Trace& t);
  void limit(Trace& t);
  void send(Trace& t);
  void record(const Trace& t);
  void publish_progress(const Trace& t);
  void log_link_changes();
  void report_datagrams(const io::LinkStats& ls);

  const config::Config& cfg_;
  CycleDevices dev_;
  TelemetryChannel& telemetry_;
  CycleInputs& inputs_;
  control::ControlLaw control_law_;
  std::unique_ptr<PredictiveMode> prediction_;  ///< the model, or none (the paper's law)
  control::AxisGains gains_;
  StateMachine machine_;
  FaultMonitor faults_;
  safety::CommandLimiter limiter_;
  RunClock run_clock_;
  TestSignal test_signal_;
  CycleStats stats_;
  CycleProgress progress_;

  util::Nanos period_ns_;
  util::Nanos delay_ns_;
  util::Nanos timeout_ns_;
  util::Nanos start_ns_ = 0;
  std::uint64_t connects_seen_ = 0;
  std::uint64_t protocol_errors_seen_ = 0;
  std::uint64_t ignored_datagrams_seen_ = 0;  // foreign + bad, as of the last report
  std::uint64_t messages_lost_seen_ = 0;
  util::Nanos datagrams_reported_ns_ = 0;  // at most one report a second
  io::LinkState link_state_seen_ = io::LinkState::disconnected;
  std::uint32_t joystick_generation_ = 0;
  bool reset_button_was_down_ = false;
  bool joystick_was_late_ = false;
  bool at_workspace_limit_ = false;
  double last_good_dz_mm_ =
      0;  ///< extension of the last good reading: the TCP while a sensor fails
};

}  // namespace contourd::runtime
