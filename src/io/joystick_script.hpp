#pragma once
// The scripted operator of `joystick.source: script` (private to sdl_joystick.cpp): points [t_s,
// jx, jy, enable] played against time. jx and jy are interpolated linearly between points (a hand
// moves the stick smoothly); enable is a step (a button is held or not): it is the value of the
// latest point at or before t. Before the first point the stick is neutral and released; after the
// last point it holds the last point. Points with equal times make a jump: the later one wins from
// that time on.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <sstream>

#include "contourd/util/result.hpp"
#include "contourd/vocabulary/joystick_script_point.hpp"

namespace contourd::io {

struct JoystickScriptSample {
  double jx = 0.0;  ///< normalised deflection [-1, 1], as the cycle should see it
  double jy = 0.0;
  bool enable = false;
};

/// Fails naming the first bad point ("joystick.script[2]: ...") and what is allowed: finite times
/// >= 0 that never decrease, deflections in [-1, 1].
inline util::Status validate_joystick_script(
    std::span<const vocabulary::JoystickScriptPoint> script) {
  for (std::size_t i = 0; i < script.size(); ++i) {
    const vocabulary::JoystickScriptPoint& p = script[i];
    std::ostringstream what;
    what << "joystick.script[" << i << "]: ";
    if (!std::isfinite(p.t_s) || p.t_s < 0.0) {
      what << "t_s = " << p.t_s << "; allowed: a finite time >= 0 s";
      return util::fail(what.str());
    }
    if (i > 0 && p.t_s < script[i - 1].t_s) {
      what << "t_s = " << p.t_s << " is before the previous point's " << script[i - 1].t_s
           << "; times must not decrease";
      return util::fail(what.str());
    }
    for (const auto& [key, value] : {std::pair{"jx", p.jx}, std::pair{"jy", p.jy}}) {
      if (!(value >= -1.0 && value <= 1.0)) {  // also rejects NaN
        what << key << " = " << value << "; allowed: -1 .. 1";
        return util::fail(what.str());
      }
    }
  }
  return {};
}

/// The stick at script time `t_s` (seconds since the script started). `script` must have passed
/// validate_joystick_script.
inline JoystickScriptSample sample_joystick_script(
    std::span<const vocabulary::JoystickScriptPoint> script, double t_s) {
  if (script.empty() || !(t_s >= script.front().t_s)) return {};
  // First point later than t_s; the one before it is the latest point at or before t_s.
  const auto next = std::upper_bound(
      script.begin(), script.end(), t_s,
      [](double t, const vocabulary::JoystickScriptPoint& p) { return t < p.t_s; });
  const vocabulary::JoystickScriptPoint& a = *(next - 1);
  if (next == script.end()) return {a.jx, a.jy, a.enable};
  const vocabulary::JoystickScriptPoint& b = *next;  // b.t_s > t_s >= a.t_s, so b.t_s > a.t_s
  const double f = (t_s - a.t_s) / (b.t_s - a.t_s);
  return {a.jx + (b.jx - a.jx) * f, a.jy + (b.jy - a.jy) * f, a.enable};
}

}  // namespace contourd::io
