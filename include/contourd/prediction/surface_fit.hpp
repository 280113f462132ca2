#pragma once
// The surface ahead of the tool (the predictive law's feed-forward). The contact points
// and surface normals the tool has measured, in the robot base frame, are kept in a ring of the
// newest `capacity` samples and fitted along the direction of travel:
//
//   s = (p - from) . d        distance along the travel direction d from the reference point
//   h = (p - from) . up       height above it, up perpendicular to d on the tool's side
//   h(s) = h0 + h1 s + h2 s^2 + h3 s^3  (least squares over the heights, and over the slopes the
//          normals give, h'(s) = -(n . d) / (n . up), weighted by slope_weight_mm)
//
// A linear profile (h2 = h3 = 0) is fitted while the samples span less than quadratic_span_mm, a
// quadratic (h3 = 0) below cubic_span_mm. The
// prediction `ahead_mm` beyond the reference point gives the height, the slope and the normal
// there (its component across the travel from the newest normals), and says whether it can be
// trusted: enough samples, spread along the travel, height residuals and normal disagreement
// within their limits, not extrapolated further than max_extrapolation of the span. What it
// assumes: the surface is smooth over the span and the distance ahead (a quadratic fits it); it
// cannot see an edge or a step before the tool has touched it. Pure computation, fixed size, no
// allocation.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "contourd/prediction/geometry.hpp"
#include "contourd/prediction/surface_fit_status.hpp"

namespace contourd::prediction {

/// One measurement: where the plate touches the surface and the surface's normal there (unit,
/// out of the surface, towards the tool), both in the base frame.
struct SurfaceSample {
  Vec3 point_mm = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  /// How much it counts in the fit (0 to 1): less when the pose it was taken at is uncertain.
  double weight = 1.0;
};

struct SurfaceFitLimits {
  std::size_t min_samples = 6;
  double min_span_mm = 5.0;         ///< samples spread at least this far along the travel
  double quadratic_span_mm = 20.0;  ///< below this span the profile is fitted as a line
  double cubic_span_mm = 0.0;     ///< from this span on a cubic (0: never): curvature that changes
  double slope_weight_mm = 10.0;  ///< a slope error of 1 weighs as a height error of this
  double max_rms_residual_mm = 0.5;       ///< height residual, RMS over the samples
  double max_rms_normal_error_deg = 3.0;  ///< measured against fitted normal, along the travel
  double max_extrapolation = 1.0;         ///< predict at most this many spans beyond the newest
  /// Beyond the newest sample, the newest sample's own point and normal plus the profile's
  /// curvature terms (its height and slope there are measured; the fit's smooth them)
  bool anchor_newest = false;
  /// Fit only the samples at most this far behind the newest along the travel (0: all of them):
  /// a quadratic describes a curved surface over a short stretch, not over the whole ring.
  double window_mm = 0.0;
  std::size_t max_samples = 0;  ///< fit at most this many of the newest samples (0: all)
};

struct SurfacePrediction {
  SurfaceFitStatus status = SurfaceFitStatus::too_few_samples;
  double height_mm = 0.0;  ///< at `ahead_mm`, above the reference point along up
  double slope = 0.0;      ///< dh/ds there
  Vec3 point_mm = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  double rms_residual_mm = 0.0;
  double rms_normal_error_deg = 0.0;
  double span_mm = 0.0;
  double curvature_per_mm = 0.0;  ///< |1/radius| of the profile, the most of newest and ahead
  double curvature_newest_per_mm = 0.0;         ///< ... at the newest sample: what has been seen
  double curvature_newest_signed_per_mm = 0.0;  ///< ... signed: > 0 the surface curves towards up
  std::size_t samples = 0;
  bool ok() const { return status == SurfaceFitStatus::ok; }
};

class SurfaceFit {
 public:
  static constexpr std::size_t capacity = 64;

  explicit SurfaceFit(const SurfaceFitLimits& limits = {}) : limits_(limits) {}

  /// Adds a sample; the oldest goes once `capacity` are kept.
  void add(const SurfaceSample& sample);
  /// Forgets every sample (a reconnect, a fault reset: the robot may have moved).
  void clear() { count_ = 0; }
  std::size_t size() const { return count_; }

  /// The surface `ahead_mm` beyond `from_mm` along `travel`, with `up` the side of the surface the
  /// tool is on (both unit, orthogonal to each other).
  SurfacePrediction predict(const Vec3& from_mm, const Vec3& travel, const Vec3& up,
                            double ahead_mm) const {
    return predict(from_mm, travel, up, ahead_mm, limits_.window_mm);
  }
  /// The same over another window (0: every sample).
  SurfacePrediction predict(const Vec3& from_mm, const Vec3& travel, const Vec3& up,
                            double ahead_mm, double window_mm) const {
    return predict(from_mm, travel, up, ahead_mm, window_mm,
                   std::numeric_limits<double>::infinity());
  }
  /// The same with the profile's curvature extrapolated at most `curve_ahead_mm` beyond the newest
  /// sample: further on, the profile goes on along its tangent there.
  SurfacePrediction predict(const Vec3& from_mm, const Vec3& travel, const Vec3& up,
                            double ahead_mm, double window_mm, double curve_ahead_mm) const;

 private:
  const SurfaceSample& at(std::size_t i) const {  // 0: oldest
    return samples_[(head_ + capacity - count_ + i) % capacity];
  }

  SurfaceFitLimits limits_;
  std::array<SurfaceSample, capacity> samples_{};
  std::size_t head_ = 0;  ///< where the next sample goes
  std::size_t count_ = 0;
};

}  // namespace contourd::prediction
