#pragma once
// How far ahead of what the tool has touched the predictive law may aim: its blind
// horizon. A command executes speed x (lag + cycle) beyond the newest contact; the surface there
// is extrapolated, and the extrapolation's error grows with that distance (about its square for
// the normal, its cube for the height). How far is safe depends on the surface, so it is learned
// from the errors the predictions really left (the measured ones, one lag later):
//
//   - it starts at start_mm after every reset (nothing is known about this surface yet);
//   - a measured error beyond its free level (ratio r > 1) shrinks it at once to the distance
//     ahead divided by r, never below min_mm. The distance is the one when this run of errors
//     began: for one lag the errors come from commands sent before the first of them, which were
//     that far ahead (the distance now has shrunk with the speed already, and dividing it again
//     would shrink the horizon once per cycle for one cause);
//   - while every error stays within its free level it grows by growth_mm_s, up to max_mm, but
//     only once the surface has turned (0.03 deg/mm): free errors on a flat lead-in say nothing
//     about the bump after it;
//   - it never exceeds max_turn_deg divided by the turn rate (deg/mm): the larger of the one at
//     the newest contact and the sharpest seen lately (the predictor's memory). The fit cannot
//     see a curvature still to come; a surface that has curved that sharply may again, and a
//     curvature is seen only once the tool is on it, one lag after the commands that needed it.
//
// The motion priority then scales the speed so that speed x (lag + cycle) stays within it.
// Pure computation, no allocation.
#include "contourd/control/params.hpp"

namespace contourd::control {

/// What one cycle of the predictive law knows for the horizon.
struct HorizonInput {
  double error_ratio = 0.0;      ///< the largest measured |error| over its free level
  double ahead_mm = 0.0;         ///< the distance ahead now (PredictedReadings::ahead_mm)
  double turn_deg_per_mm = 0.0;  ///< the turn rate at the newest contact
  double seen_deg_per_mm = 0.0;  ///< the sharpest turn rate seen lately (the predictor's memory)
  double lag_s = 0.0;            ///< the robot's lag in use
};

class BlindHorizon {
 public:
  explicit BlindHorizon(const PredictionParams& params) : params_(params) { reset(); }

  void reset() {
    allowed_mm_ = params_.horizon_start_mm;
    turn_seen_deg_per_mm_ = 0.0;
    event_ahead_mm_ = 0.0;
    event_left_s_ = 0.0;
  }
  /// One cycle of `dt_s`. Returns the horizon allowed for this cycle's command.
  double update(const HorizonInput& in, double dt_s);
  /// The horizon learned from the errors (before the curvature's limit).
  double allowed_mm() const { return allowed_mm_; }
  double turn_seen_deg_per_mm() const { return turn_seen_deg_per_mm_; }

 private:
  PredictionParams params_;
  double allowed_mm_ = 0.0;
  double turn_seen_deg_per_mm_ = 0.0;  ///< the newest input's seen_deg_per_mm
  double event_ahead_mm_ = 0.0;        ///< the distance ahead when the current run of errors began
  double event_left_s_ = 0.0;          ///< how much longer errors count as that run's
};

}  // namespace contourd::control
