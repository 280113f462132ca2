#pragma once
// The daemon's supervisor state machine (pure logic, one call per cycle):
//
//   waiting_for_robot --link up--> ready --joystick seen in neutral--> running
//          ^                         ^                                    |
//          |                         +------ operator reset (neutral) --- fault <-- any fault
//          +---------------- link lost (from any state; a fault if it happens while running)
//
// - waiting_for_robot: no link, nothing can be sent.
// - ready: frames go out without MOTION (the robot holds, its watchdog stays fed).
// - running: frames carry MOTION (never in --dry-run).
// - fault: latched with its reason; a STOP frame on entry, then frames without MOTION; cleared
//   only by a deliberate operator reset (joystick reset button or SIGUSR1), never by itself.
// After start-up, a fault reset, a joystick reconnect, a new robot connection or a mode change,
// motion resumes only once the joystick has been seen in neutral (no jump-start).
#include <cstdint>

#include "contourd/runtime/fault.hpp"

namespace contourd::runtime {

enum class State : std::uint8_t { waiting_for_robot, ready, running, fault };
const char* to_string(State s);

struct Observation {
  bool link_connected = false;
  bool new_connection = false;      ///< the link (re)connected since the last cycle
  bool joystick_neutral = false;    ///< both axes inside the deadzone
  bool joystick_replugged = false;  ///< generation changed since the last cycle
  bool mode_changed = false;
  bool reset_request = false;  ///< reset button or SIGUSR1
  Fault fault = Fault::none;   ///< the first fault detected this cycle, if any
  /// The robot says it can move (io::RobotCondition::ok): an EGM session that has not started,
  /// motors off, a tripped watchdog keep `ready` from becoming `running`.
  bool robot_ready = true;
};

struct Decision {
  State state = State::waiting_for_robot;
  Fault fault = Fault::none;       ///< the latched fault (none unless state == fault)
  bool motion = false;             ///< set the MOTION flag on this cycle's frame
  bool send_stop = false;          ///< send a STOP frame this cycle (fault entry)
  bool reset_controllers = false;  ///< clear PID state (entering running from elsewhere)
  bool entered_fault = false;
};

class StateMachine {
 public:
  explicit StateMachine(bool dry_run) : dry_run_(dry_run) {}
  Decision step(const Observation& obs);
  State state() const { return state_; }
  Fault latched() const { return latched_; }

 private:
  bool dry_run_;
  State state_ = State::waiting_for_robot;
  Fault latched_ = Fault::none;
};

}  // namespace contourd::runtime
