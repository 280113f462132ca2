#pragma once
// The real-time cycle, as in the paper. One cycle, run_once(), is these stages, in this order,
// and nothing else (tests/runtime/cycle_shape_test.py holds run_once to this list):
//
//   wait_for_sync     sync: a GPIO edge, the robot's status frame or the timer (or a timeout)
//   observe_robot     the link polled and its news reported (LinkReport), the run's clock, the
//                     robot's status to the predictive mode
//   wait_sync_delay   the constant delay between sync and sensing (paper 4.1)
//   read_inputs       joystick, tool sensors (the reading to the predictive mode), reloaded
//                     settings
//   check_faults      the first fault of this cycle (FaultMonitor), or the operator's stop
//   decide            the state machine's decision (StateMachine)
//   compute           the control law (control::ControlLaw), with the predictive mode's
//                     readings when it has them (PredictiveMode)
//   limit             every limit on the command (safety::CommandLimiter)
//   send              the frame to the robot
//   record            the cycle's telemetry row
//   publish_progress  the heartbeat and the state for a supervisor (CycleProgress)
//
// Owns nothing but its stages' collaborators and a little state: the devices, the telemetry
// channel and the inputs from other threads (stop, reset, reloaded settings) are handed in.
// After construction nothing in run_once() allocates, locks or makes an unbounded system call.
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
#include "contourd/runtime/edges.hpp"
#include "contourd/runtime/fault_monitor.hpp"
#include "contourd/runtime/joystick_edges.hpp"
#include "contourd/runtime/link_report.hpp"
#include "contourd/runtime/predictive_mode.hpp"
#include "contourd/runtime/run_clock.hpp"
#include "contourd/runtime/state_machine.hpp"
#include "contourd/runtime/telemetry.hpp"
#include "contourd/runtime/test_signal.hpp"
#include "contourd/safety/command_limiter.hpp"
#include "contourd/safety/step_time.hpp"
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
    bool new_connection = false;  ///< a connection was made since the last cycle
    util::Nanos run_time = 0;
    util::Nanos t_polled = 0;  ///< when observe_robot() looked at the link
    util::Nanos t_wake = 0;
    util::Nanos t_read = 0;
    util::Nanos t_compute = 0;
    util::Nanos t_sent = 0;
    io::JoystickState joystick;
    JoystickChanges joystick_changes;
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
    double step_fraction = 0.0;  ///< of the period's step the elapsed time allowed (StepTime)
    bool workspace_held = false;
    io::SendStatus sent = io::SendStatus::not_connected;
    bool overrun = false;
  };

  // The stages, in their order.
  bool wait_for_sync(Trace& t);  ///< false: a stop was requested while waiting
  void observe_robot(Trace& t);
  void wait_sync_delay(Trace& t);
  void read_inputs(Trace& t);
  void check_faults(Trace& t);
  void decide(Trace& t);
  void compute(Trace& t);
  void limit(Trace& t);
  void send(Trace& t);
  void record(const Trace& t);
  void publish_progress(const Trace& t);

  void apply_reloaded_settings(Trace& t);
  void robot_connected();

  CycleDevices dev_;
  TelemetryChannel& telemetry_;
  CycleInputs& inputs_;
  control::ControlLaw control_law_;
  std::unique_ptr<PredictiveMode> prediction_;  ///< the model, or none (the paper's law)
  control::AxisGains gains_;                    ///< the test signal's set points are on them
  StateMachine machine_;
  FaultMonitor faults_;
  safety::CommandLimiter limiter_;
  safety::StepTime step_time_;
  bool streams_references_;  ///< EGM: the robot follows the reference's time, not a move time
  RunClock run_clock_;
  TestSignal test_signal_;
  LinkReport link_report_;
  JoystickEdges joystick_edges_;
  RisingEdge workspace_reached_;  ///< logged once each time the box holds a translation back
  CycleStats stats_;
  CycleProgress progress_;

  util::Nanos period_ns_;
  util::Nanos delay_ns_;
  util::Nanos timeout_ns_;
  util::Nanos start_ns_ = 0;  ///< the first cycle's start: telemetry's t_s counts from it
  /// Extension of the last good reading: the TCP while a sensor fails.
  double last_good_dz_mm_ = 0;
};

}  // namespace contourd::runtime
