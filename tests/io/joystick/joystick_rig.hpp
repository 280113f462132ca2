#pragma once
// Test helper: an SdlJoystick and the virtual sticks plugged into it. Every SDL call goes through
// run_on_sdl_thread, so SDL only ever runs on the joystick's pump thread, as in the daemon; each
// helper returns once the pump has published the state that follows the change.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "contourd/io/sdl_joystick.hpp"
#include "contourd/util/time.hpp"
#include "sdl_virtual_joystick.hpp"

namespace contourd::io::testing {

/// A clock the test steps by hand: t_ns follows it, not the wall clock.
class ManualClock {
 public:
  void set_s(double t_s) { now_->store(util::seconds_to_ns(t_s)); }
  void set_ns(util::Nanos t) { now_->store(t); }
  std::function<util::Nanos()> function() const {
    return [now = now_] { return now->load(); };
  }

 private:
  std::shared_ptr<std::atomic<util::Nanos>> now_ = std::make_shared<std::atomic<util::Nanos>>(0);
};

/// A plain stick config: axes 0/1 without inversion (the default inverts y), enable 0, reset 1.
inline SdlJoystickOptions stick_config(std::string device) {
  SdlJoystickOptions c;
  c.source = JoystickSource::sdl;
  c.device = std::move(device);
  c.axis_x = 0;
  c.axis_y = 1;
  c.invert_x = false;
  c.invert_y = false;
  c.enable_button = 0;
  c.reset_button = 1;
  return c;
}

class JoystickRig {
 public:
  explicit JoystickRig(const SdlJoystickOptions& c,
                       SdlJoystick::Clock clock = util::monotonic_now_ns)
      : owned_(open_or_fail(c, std::move(clock))), js(*owned_) {}
  ~JoystickRig() {
    js.run_on_sdl_thread([this] { sticks_.clear(); });
  }
  JoystickRig(const JoystickRig&) = delete;
  JoystickRig& operator=(const JoystickRig&) = delete;

  /// Plugs a virtual stick; returns its handle for the calls below.
  std::size_t plug(const std::string& name, int axes, int buttons) {
    js.run_on_sdl_thread([&] {
      util::Result<std::unique_ptr<SdlVirtualJoystick>> attached =
          SdlVirtualJoystick::attach(name, axes, buttons);
      if (!attached.ok()) throw std::runtime_error(attached.error());
      sticks_.push_back(attached.take());
    });
    return sticks_.size() - 1;
  }
  void unplug(std::size_t stick) {
    js.run_on_sdl_thread([&] { sticks_.at(stick).reset(); });
  }
  void set_axis(std::size_t stick, int axis, std::int16_t raw) {
    js.run_on_sdl_thread([&] { done(sticks_.at(stick)->set_axis(axis, raw)); });
  }
  void set_button(std::size_t stick, int button, bool pressed) {
    js.run_on_sdl_thread([&] { done(sticks_.at(stick)->set_button(button, pressed)); });
  }
  /// One more pump iteration (e.g. after stepping a ManualClock).
  void step() {
    js.run_on_sdl_thread([] {});
  }

  /// The joystick under test; a failed open has already failed the test.
  static std::unique_ptr<SdlJoystick> open_or_fail(const SdlJoystickOptions& c,
                                                   SdlJoystick::Clock clock) {
    util::Result<std::unique_ptr<SdlJoystick>> opened = SdlJoystick::open(c, std::move(clock));
    if (!opened.ok()) throw std::runtime_error("SdlJoystick::open: " + opened.error());
    return opened.take();
  }

 private:
  /// A virtual stick's refusal reaches the test through run_on_sdl_thread.
  static void done(const util::Status& s) {
    if (!s.ok()) throw std::runtime_error(s.error());
  }

  std::unique_ptr<SdlJoystick> owned_;

 public:
  SdlJoystick& js;

 private:
  std::vector<std::unique_ptr<SdlVirtualJoystick>> sticks_;  // touched on the SDL thread only
};

}  // namespace contourd::io::testing
