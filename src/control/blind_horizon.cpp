#include "contourd/control/blind_horizon.hpp"

#include <algorithm>
#include <cmath>

namespace contourd::control {
namespace {
constexpr double time_rounding_s = 1e-9;  ///< a lag of whole cycles ends on its last cycle
/// The horizon grows only once the surface has turned at least this much per mm (above the
/// normals' noise, 0.2 deg over 20 mm): a flat lead-in is no licence to race into a bump.
constexpr double min_turn_to_grow_deg_per_mm = 0.03;
}  // namespace

double BlindHorizon::update(const HorizonInput& in, double dt_s) {
  event_left_s_ -= dt_s;
  if (!std::isfinite(in.error_ratio) || in.error_ratio > 1.0) {
    if (event_left_s_ <= time_rounding_s) {
      event_ahead_mm_ = in.ahead_mm;
      event_left_s_ = std::isfinite(in.lag_s) ? std::max(in.lag_s, 0.0) : 0.0;
    }
    const double shrunk = std::isfinite(in.error_ratio) ? event_ahead_mm_ / in.error_ratio : 0.0;
    allowed_mm_ = std::min(allowed_mm_, shrunk);
  } else {
    // Free errors on a surface that has not turned prove nothing about one that will.
    if (in.seen_deg_per_mm >= min_turn_to_grow_deg_per_mm) {
      allowed_mm_ += params_.horizon_growth_mm_s * dt_s;
    }
  }
  allowed_mm_ = std::clamp(allowed_mm_, params_.horizon_min_mm, params_.horizon_max_mm);
  turn_seen_deg_per_mm_ = std::isfinite(in.seen_deg_per_mm) ? in.seen_deg_per_mm : 0.0;
  const double turn =
      std::max(turn_seen_deg_per_mm_, std::isfinite(in.turn_deg_per_mm) ? in.turn_deg_per_mm : 0.0);
  double allowed = allowed_mm_;
  if (turn > 0.0) allowed = std::min(allowed, params_.max_turn_deg / turn);
  return std::max(params_.horizon_min_mm, allowed);
}

}  // namespace contourd::control
