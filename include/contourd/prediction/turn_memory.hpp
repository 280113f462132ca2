#pragma once
// How fast the surface turns under the tool, from the contact normals alone (the tool's precise
// measurement: 0.2 deg of scatter, against the heights' shaft and robot errors), and what the
// predictive law remembers of it.
//
//   - the turn rate at a contact: the signed angle between its normal and the normal of the
//     contact about turn_span_mm (20 mm) back along the path, per mm (rad/mm; positive turns
//     towards the travel). Over 20 mm the scatter leaves 0.014 deg/mm;
//   - its change: the difference of two such rates turn_span_mm apart, per mm (rad/mm^2);
//   - the sharpest rate and the fastest change seen, remembered with exponential fading over
//     memory_mm (300 mm) of path: a surface that has curved that sharply may again, but one
//     sharp feature does not slow the rest of a long object;
//   - how far back the rate at the newest contact has held (the same sign, at least half of it):
//     the fit's curvature is extrapolated ahead no further than it has been seen behind.
// Rates measured over less than turn_span_mm (right after a reset) are used for the newest
// contact but not remembered. Fixed size, no allocation.
#include <array>
#include <cstddef>

#include "contourd/prediction/geometry.hpp"

namespace contourd::prediction {

class TurnMemory {
 public:
  static constexpr double turn_span_mm = 20.0;
  static constexpr double min_span_mm = 5.0;  ///< a rate over less is no rate at all
  static constexpr double memory_mm = 300.0;

  /// Forget everything (a reset, a step: the surface before it says nothing about after).
  void clear();
  /// Start the rates over but keep what was remembered (readings at an end stop: no contacts).
  void restart() { count_ = 0; }
  /// A contact `path_mm` along the path from the reset, its normal and the travel there (unit,
  /// along the surface).
  void add(double path_mm, const Vec3& normal, const Vec3& travel);

  /// |turn rate| at the newest contact, rad/mm (0 without one).
  double rate_per_mm() const { return count_ > 0 ? std::abs(mark(0).rate_per_mm) : 0.0; }
  /// The sharpest |turn rate| remembered, rad/mm.
  double sharpest_per_mm() const { return sharpest_per_mm_; }
  /// The fastest change of the turn rate remembered, rad/mm^2.
  double fastest_change_per_mm2() const { return fastest_change_per_mm2_; }
  /// How far back the newest rate has held, mm; infinite where the surface is flat (below
  /// flat_per_mm: an extrapolation turns the normal by too little to matter).
  double held_mm() const;

  static constexpr double flat_per_mm = 0.0002;  ///< 0.011 deg/mm

 private:
  struct Mark {
    double path_mm = 0.0;
    Vec3 normal = Vec3::UnitZ();
    double rate_per_mm = 0.0;  ///< signed, up to this contact
    bool full_span = false;    ///< measured over turn_span_mm (else over less: not remembered)
  };
  static constexpr std::size_t capacity = 32;
  const Mark& mark(std::size_t back) const {
    return marks_[(head_ + capacity - 1 - back) % capacity];
  }

  std::array<Mark, capacity> marks_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  double sharpest_per_mm_ = 0.0;
  double fastest_change_per_mm2_ = 0.0;
};

}  // namespace contourd::prediction
