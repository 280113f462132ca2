#include "contourd/runtime/state_machine.hpp"

namespace contourd::runtime {

Decision StateMachine::step(const Observation& obs) {
  Decision d;
  // A dead link is a fault only once motion had started: waiting for the robot is normal.
  Fault fault = obs.fault;
  if (fault == Fault::none && state_ == State::running && !obs.link_connected) {
    fault = Fault::link_down;
  }
  if (fault != Fault::none && state_ != State::fault) {
    state_ = State::fault;
    latched_ = fault;
    d.entered_fault = true;
    d.send_stop = obs.link_connected;
  }

  switch (state_) {
    case State::fault:
      // Cleared only deliberately, with the cause gone and the stick in neutral.
      if (obs.reset_request && obs.fault == Fault::none && obs.joystick_neutral &&
          obs.link_connected) {
        state_ = State::ready;
        latched_ = Fault::none;
      }
      break;
    case State::waiting_for_robot:
      if (obs.link_connected) state_ = State::ready;
      break;
    case State::ready:
      if (!obs.link_connected) {
        state_ = State::waiting_for_robot;
      } else if (obs.robot_ready && obs.joystick_neutral && !obs.joystick_replugged &&
                 !obs.mode_changed && !obs.new_connection) {
        state_ = State::running;
        d.reset_controllers = true;
      }
      break;
    case State::running:
      // No jump-start at the old deflection: back to ready until neutral is seen again.
      if (obs.joystick_replugged || obs.mode_changed || obs.new_connection) state_ = State::ready;
      break;
  }

  d.state = state_;
  d.fault = latched_;
  d.motion = state_ == State::running && !dry_run_;
  return d;
}

const char* to_string(State s) {
  switch (s) {
    case State::waiting_for_robot:
      return "waiting_for_robot";
    case State::ready:
      return "ready";
    case State::running:
      return "running";
    case State::fault:
      return "fault";
  }
  return "unknown";
}

}  // namespace contourd::runtime
