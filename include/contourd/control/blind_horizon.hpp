#pragma once
// How far ahead of what the tool has touched the predictive law may aim (issue 14): its blind
// horizon. A command executes speed x (lag + cycle) beyond the newest contact; the surface there
// is extrapolated, and the extrapolation's error grows with that distance (about its square for
// the normal, its cube for the height). How far is safe depends on the surface, so it is learned
// from the errors the predictions really left (the measured ones, one lag later):
//
//   - it starts at start_mm after every reset (nothing is known about this surface yet);
//   - a measured error beyond its free level (ratio r > 1) shrinks it at once to the distance
//     ahead now divided by r, never below min_mm;
//   - while every error stays within its free level it grows by growth_mm_s, up to max_mm;
//   - it never exceeds max_turn_deg divided by the fitted curvature (deg/mm).
//
// The motion priority then scales the speed so that speed x (lag + cycle) stays within it.
// Pure computation, no allocation.
#include "contourd/control/params.hpp"

namespace contourd::control {

class BlindHorizon {
 public:
  explicit BlindHorizon(const PredictionParams& params) : params_(params) { reset(); }

  void reset() { allowed_mm_ = params_.horizon_start_mm; }
  /// One cycle of `dt_s`: `error_ratio` the largest measured |error| over its free level,
  /// `ahead_mm` the distance ahead now, `turn_deg_per_mm` the fitted curvature. Returns the
  /// horizon allowed for this cycle's command.
  double update(double error_ratio, double ahead_mm, double turn_deg_per_mm, double dt_s);
  double allowed_mm() const { return allowed_mm_; }

 private:
  PredictionParams params_;
  double allowed_mm_ = 0.0;
};

}  // namespace contourd::control
