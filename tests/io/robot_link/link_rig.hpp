#pragma once
// Shared by the robot link tests: loopback link options, opening, and a bounded driver loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>

#include <memory>
#include "contourd/io/asio_robot_link.hpp"
#include "contourd/util/time.hpp"
#include "fake_robot_server.hpp"

namespace contourd::io::test {

inline constexpr util::Nanos ms = 1'000'000;

inline RobotLinkOptions loopback_config(std::uint16_t port) {
  RobotLinkOptions c;
  c.host = "127.0.0.1";
  c.port = port;
  c.connect_timeout_s = 1.0;
  c.reconnect_backoff_max_s = 0.5;
  c.io_timeout_s = 0.05;
  return c;
}

/// The link for `options`, which the test expects to open.
inline std::unique_ptr<AsioRobotLink> open_link(const RobotLinkOptions& options) {
  util::Result<std::unique_ptr<AsioRobotLink>> opened = AsioRobotLink::open(options);
  EXPECT_TRUE(opened.ok()) << opened.error();
  return opened.ok() ? opened.take() : nullptr;
}

/// Drives the link (wait_status in 5 ms slices) until ready() or `guard` real time has passed.
/// The guard only ends a test that would otherwise hang; nothing asserts on elapsed time.
template <class Ready>
bool drive_until(RobotLink& link, Ready ready, util::Nanos guard = 3000 * ms) {
  const util::Nanos end = util::monotonic_now_ns() + guard;
  while (!ready()) {
    const util::Nanos now = util::monotonic_now_ns();
    if (now > end) return false;
    link.wait_status(std::min(now + 5 * ms, end));
  }
  return true;
}

/// Drives the link until it is connected and the fake robot has accepted that connection (the
/// kernel completes a connect before the server gets round to accept() it).
inline bool connect_to(RobotLink& link, const fakes::FakeRobotServer& robot,
                       util::Nanos guard = 3000 * ms) {
  if (!drive_until(
          link, [&] { return link.state() == LinkState::connected; }, guard)) {
    return false;
  }
  return robot.wait_for_connections(link.stats().connects, std::chrono::milliseconds(guard / ms));
}

/// "robot 127.0.0.1:<port>: <text>", the form of every last_error() of a loopback link.
inline std::string loopback_error(std::uint16_t port, const std::string& text) {
  return "robot 127.0.0.1:" + std::to_string(port) + ": " + text;
}

}  // namespace contourd::io::test
