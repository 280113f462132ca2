#pragma once
// A software joystick attached to SDL (SDL_JoystickAttachVirtualEx): SDL reports it like a plugged
// device, so whatever reads it goes through the real SDL open/update/read path. SdlJoystick uses it
// to play `joystick.source: script`; tests use it to plug, move and unplug sticks.
//
// Thread rule: SDL is driven by SdlJoystick's pump thread alone, so attach, use and destroy an
// SdlVirtualJoystick only on that thread (SdlJoystick::run_on_sdl_thread), and destroy it before
// the SdlJoystick that runs SDL (SDL_Quit frees every virtual device and open handle).
// Header-only, private to the io room; the joystick tests include it from src/io/ to plug their
// own sticks.
#include <SDL.h>

#include <cstdint>
#include <memory>
#include <string>

#include "contourd/io/sdl_joystick.hpp"
#include "contourd/util/result.hpp"

namespace contourd::io {

class SdlVirtualJoystick {
 public:
  /// Attaches the device (SDL sends SDL_JOYDEVICEADDED) and opens a handle to drive it; fails
  /// on a count beyond what SDL can number, or when SDL refuses.
  static util::Result<std::unique_ptr<SdlVirtualJoystick>> attach(const std::string& name, int axes,
                                                                  int buttons) {
    constexpr int most = max_sdl_control_index + 1;
    if (axes < 0 || axes > most || buttons < 0 || buttons > most) {
      return util::fail("virtual joystick '" + name + "': " + std::to_string(axes) + " axes, " +
                        std::to_string(buttons) + " buttons; allowed: 0 .. " +
                        std::to_string(most) + " of each");
    }
    SDL_VirtualJoystickDesc desc{};
    desc.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    // Not SDL_JOYSTICK_TYPE_GAMECONTROLLER: SDL would rest axes 4 and 5 (triggers) at -32768.
    desc.type = SDL_JOYSTICK_TYPE_FLIGHT_STICK;
    desc.naxes = static_cast<Uint16>(axes);
    desc.nbuttons = static_cast<Uint16>(buttons);
    desc.name = name.c_str();  // SDL copies it
    const int index = SDL_JoystickAttachVirtualEx(&desc);
    if (index < 0) {
      return util::fail("virtual joystick '" + name +
                        "': SDL_JoystickAttachVirtualEx failed: " + SDL_GetError());
    }
    SDL_Joystick* handle = SDL_JoystickOpen(index);
    if (handle == nullptr) {
      const std::string error = SDL_GetError();
      SDL_JoystickDetachVirtual(index);
      return util::fail("virtual joystick '" + name + "': SDL_JoystickOpen failed: " + error);
    }
    return std::unique_ptr<SdlVirtualJoystick>(new SdlVirtualJoystick(handle));
  }

  /// Detaches the device (SDL sends SDL_JOYDEVICEREMOVED) and closes the driving handle.
  ~SdlVirtualJoystick() {
    // Device indices shift as devices come and go; find ours by its instance id.
    for (int i = 0, n = SDL_NumJoysticks(); i < n; ++i) {
      if (SDL_JoystickGetDeviceInstanceID(i) == instance_id_) {
        SDL_JoystickDetachVirtual(i);
        break;
      }
    }
    SDL_JoystickClose(handle_);
  }

  SdlVirtualJoystick(const SdlVirtualJoystick&) = delete;
  SdlVirtualJoystick& operator=(const SdlVirtualJoystick&) = delete;

  /// The raw SDL axis value; readers see it after their next SDL_JoystickUpdate.
  util::Status set_axis(int axis, std::int16_t raw) {
    if (SDL_JoystickSetVirtualAxis(handle_, axis, raw) == 0) return {};
    return util::fail("virtual joystick: axis " + std::to_string(axis) + ": " + SDL_GetError());
  }

  util::Status set_button(int button, bool pressed) {
    if (SDL_JoystickSetVirtualButton(handle_, button, pressed ? SDL_PRESSED : SDL_RELEASED) == 0) {
      return {};
    }
    return util::fail("virtual joystick: button " + std::to_string(button) + ": " + SDL_GetError());
  }

  SDL_JoystickID instance_id() const { return instance_id_; }

 private:
  explicit SdlVirtualJoystick(SDL_Joystick* handle)
      : handle_(handle), instance_id_(SDL_JoystickInstanceID(handle)) {}

  SDL_Joystick* handle_ = nullptr;
  SDL_JoystickID instance_id_ = -1;
};

}  // namespace contourd::io
