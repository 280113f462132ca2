#include "devices.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include "contourd/io/asio_robot_link.hpp"
#include "contourd/io/gpiod_sync.hpp"
#include "contourd/io/iio_tool_sensors.hpp"
#include "contourd/io/robot_sync.hpp"
#include "contourd/io/sdl_joystick.hpp"
#include "contourd/io/timer_sync.hpp"

namespace contourd::daemon {
namespace {

template <class Device>
std::unique_ptr<Device> take(io::Opened<Device> opened, std::vector<std::string>& errors) {
  if (!opened.ok()) errors.push_back(opened.error());
  return opened.take();
}

// The pump thread opens the device asynchronously; give it a moment before calling it missing.
bool wait_connected(io::Joystick& js, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (js.latest().connected) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return js.latest().connected;
}

}  // namespace

DeviceSet open_devices(const config::Config& cfg) {
  DeviceSet d;
  d.link = take<io::RobotLink>(io::AsioRobotLink::open(cfg.robot), d.errors);

  switch (cfg.sync.source) {
    case config::SyncSource::gpio:
      d.sync =
          take<io::SyncSource>(io::GpiodSync::open(cfg.sync.gpio, cfg.cycle.period_s), d.errors);
      break;
    case config::SyncSource::robot:
      if (d.link) d.sync = std::make_unique<io::RobotSync>(*d.link);
      break;
    case config::SyncSource::timer:
      d.sync = take<io::SyncSource>(io::TimerSync::open(cfg.cycle.period_s), d.errors);
      break;
  }

  d.sensors = take<io::ToolSensors>(io::IioToolSensors::open(cfg.sensors), d.errors);

  // A hand-held stick is pumped eight times per cycle (at most 1 kHz, at least 50 Hz): fresh
  // enough for any cycle, and at 150 ms the pump wakes 53 times a second instead of 1,000. A
  // script keeps the 1 kHz pump: read() waits for the pump to play the cycle's run time, and
  // the cycle may not wake it (no locks in the cycle).
  io::SdlJoystickOptions joystick = cfg.joystick;
  if (joystick.source == io::JoystickSource::sdl) {
    joystick.poll_period_ns = std::clamp<util::Nanos>(util::seconds_to_ns(cfg.cycle.period_s / 8.0),
                                                      1'000'000, 20'000'000);
  }
  io::Opened<io::SdlJoystick> js = io::SdlJoystick::open(joystick);
  if (!js.ok()) {
    d.errors.push_back(js.error());
  } else if (std::unique_ptr<io::SdlJoystick> stick = js.take();
             !wait_connected(*stick, std::chrono::milliseconds(500))) {
    d.errors.push_back("joystick: no joystick matching " + stick->selection_description());
  } else {
    d.joystick = std::move(stick);
  }
  return d;
}

}  // namespace contourd::daemon
