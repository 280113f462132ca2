#pragma once
// StubRobotLink: an io::RobotLink with nothing behind it, whose state, statistics, newest status
// and error text the test sets directly: for unit tests of what the cycle's collaborators make of
// a link (the cycle's own tests run the real links against fake robots).
#include "contourd/io/robot_link.hpp"

namespace contourd::fakes {

class StubRobotLink final : public io::RobotLink {
 public:
  void poll(util::Nanos /*now_ns*/) override {}
  bool wait_status(util::Nanos /*deadline_ns*/) override { return false; }
  io::SendStatus send(protocol::CommandFrame /*frame*/) override { return send_status; }
  io::LinkState state() const override { return link_state; }
  const io::StatusEvent& latest_status() const override { return status; }
  const io::LinkStats& stats() const override { return link_stats; }
  io::RobotCondition condition() const override { return robot_condition; }
  const char* last_error() const override { return error; }

  io::LinkState link_state = io::LinkState::disconnected;
  io::LinkStats link_stats;
  io::StatusEvent status;
  io::RobotCondition robot_condition = io::RobotCondition::ok;
  io::SendStatus send_status = io::SendStatus::sent;
  const char* error = "";
};

}  // namespace contourd::fakes
