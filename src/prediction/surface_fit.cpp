#include "contourd/prediction/surface_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace contourd::prediction {
namespace {

/// Normals this close to the travel direction give no slope (a wall, not a surface).
constexpr double min_normal_up = 0.1;
constexpr double direction_tolerance = 1e-6;

}  // namespace

const char* to_string(SurfaceFitStatus s) {
  switch (s) {
    case SurfaceFitStatus::ok:
      return "ok";
    case SurfaceFitStatus::too_few_samples:
      return "too_few_samples";
    case SurfaceFitStatus::too_short:
      return "too_short";
    case SurfaceFitStatus::no_travel:
      return "no_travel";
    case SurfaceFitStatus::poor_heights:
      return "poor_heights";
    case SurfaceFitStatus::inconsistent_normals:
      return "inconsistent_normals";
    case SurfaceFitStatus::too_far_ahead:
      return "too_far_ahead";
  }
  return "unknown";
}

void SurfaceFit::add(const SurfaceSample& sample) {
  samples_[head_] = sample;
  head_ = (head_ + 1) % capacity;
  count_ = std::min(count_ + 1, capacity);
}

SurfacePrediction SurfaceFit::predict(const Vec3& from_mm, const Vec3& travel, const Vec3& up,
                                      double ahead_mm, double window_mm,
                                      double curve_ahead_mm) const {
  SurfacePrediction out;
  out.samples = count_;
  if (std::abs(travel.norm() - 1.0) > direction_tolerance ||
      std::abs(up.norm() - 1.0) > direction_tolerance ||
      std::abs(travel.dot(up)) > direction_tolerance) {
    out.status = SurfaceFitStatus::no_travel;
    return out;
  }
  if (count_ < limits_.min_samples) {
    out.status = SurfaceFitStatus::too_few_samples;
    return out;
  }
  // The window: the newest max_samples, no further than window_mm behind the newest along the
  // travel (at one place, the newest readings tell most about the surface there).
  const std::size_t first =
      limits_.max_samples > 0 && count_ > limits_.max_samples ? count_ - limits_.max_samples : 0;
  const double s_newest = count_ > 0 ? (at(count_ - 1).point_mm - from_mm).dot(travel) : 0.0;
  const double s_from =
      window_mm > 0.0 ? s_newest - window_mm : -std::numeric_limits<double>::infinity();
  const auto in_window = [&](const SurfaceSample& smp) {
    return (smp.point_mm - from_mm).dot(travel) >= s_from;
  };
  std::size_t used = 0;
  double s_min = 0.0, s_max = 0.0;
  for (std::size_t i = first; i < count_; ++i) {
    if (!in_window(at(i))) continue;
    const double s = (at(i).point_mm - from_mm).dot(travel);
    s_min = used == 0 ? s : std::min(s_min, s);
    s_max = used == 0 ? s : std::max(s_max, s);
    ++used;
  }
  out.samples = used;
  if (used < limits_.min_samples) {
    out.status = SurfaceFitStatus::too_few_samples;
    return out;
  }
  out.span_mm = s_max - s_min;
  if (out.span_mm < limits_.min_span_mm) {
    out.status = SurfaceFitStatus::too_short;
    return out;
  }
  // The profile's order: a line over a short span, a quadratic, a cubic over a long one.
  int order = out.span_mm >= limits_.quadratic_span_mm ? 2 : 1;
  if (order == 2 && limits_.cubic_span_mm > 0.0 && out.span_mm >= limits_.cubic_span_mm) order = 3;
  // Normal equations of the weighted least squares in (h0, h1, h2, h3), s scaled by the span so
  // that they stay well conditioned whatever the units.
  using Vec4 = Eigen::Vector4d;
  const double scale = std::max(out.span_mm, 1.0);   // samples at one place: the normals' slope
  const double w = limits_.slope_weight_mm / scale;  // slope rows in scaled s
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Vec4 atb = Vec4::Zero();
  Vec3 across_sum = Vec3::Zero();
  double weight_sum = 0.0;
  for (std::size_t i = first; i < count_; ++i) {
    const SurfaceSample& smp = at(i);
    if (!in_window(smp)) continue;
    const Vec3 rel = smp.point_mm - from_mm;
    const double u = rel.dot(travel) / scale;
    const double wt = smp.weight;
    Vec4 height_row(1.0, u, u * u, u * u * u);
    height_row.tail(3 - order).setZero();
    ata += wt * height_row * height_row.transpose();
    atb += wt * height_row * rel.dot(up);
    const double n_up = smp.normal.dot(up);
    if (n_up > min_normal_up) {
      // w dh/du = w (h1 + 2 h2 u + 3 h3 u^2), with dh/du = scale dh/ds = -scale (n.d) / (n.up)
      Vec4 slope_row(0.0, w, 2.0 * u * w, 3.0 * u * u * w);
      slope_row.tail(3 - order).setZero();
      ata += wt * slope_row * slope_row.transpose();
      atb += wt * slope_row * (w * -scale * smp.normal.dot(travel) / n_up);
    }
    across_sum += wt * (smp.normal - smp.normal.dot(travel) * travel - smp.normal.dot(up) * up);
    weight_sum += wt;
  }
  for (int k = order + 1; k <= 3; ++k) ata(k, k) = 1.0;  // unused terms: 0, not singular
  const Vec4 x = ata.ldlt().solve(atb);
  const auto fitted_height = [&](double s) {
    const double u = s / scale;
    return x(0) + u * (x(1) + u * (x(2) + u * x(3)));
  };
  const auto fitted_slope = [&](double s) {
    const double u = s / scale;
    return (x(1) + u * (2.0 * x(2) + u * 3.0 * x(3))) / scale;
  };
  // Anchored: from the newest sample on, its own height and slope plus the fit's change.
  const SurfaceSample& newest = at(count_ - 1);
  const Vec3 newest_rel = newest.point_mm - from_mm;
  const double newest_s = newest_rel.dot(travel);
  const double n_up = newest.normal.dot(up);
  const bool anchored = limits_.anchor_newest && n_up > min_normal_up;
  const double dh = anchored ? newest_rel.dot(up) - fitted_height(newest_s) : 0.0;
  const double dslope = anchored ? -newest.normal.dot(travel) / n_up - fitted_slope(newest_s) : 0.0;
  const auto height = [&](double s) {
    const double beyond = std::max(0.0, s - newest_s);
    return fitted_height(s) + (s >= newest_s ? dh + dslope * beyond : 0.0);
  };
  const auto slope = [&](double s) { return fitted_slope(s) + (s >= newest_s ? dslope : 0.0); };
  // Quality on the samples themselves.
  double residual_sq = 0.0, normal_error_sq = 0.0;
  for (std::size_t i = first; i < count_; ++i) {
    const SurfaceSample& smp = at(i);
    if (!in_window(smp)) continue;
    const Vec3 rel = smp.point_mm - from_mm;
    const double s = rel.dot(travel);
    const double r = rel.dot(up) - height(s);
    residual_sq += smp.weight * r * r;
    // The measured normal and the fitted one, both in the plane of travel and up.
    const double a_measured = std::atan2(-smp.normal.dot(travel), smp.normal.dot(up));
    const double a_fitted = std::atan(slope(s));
    normal_error_sq += smp.weight * (a_measured - a_fitted) * (a_measured - a_fitted);
  }
  // Weighted means (all weights zero: the samples say nothing, and the fit is refused below).
  const double n = weight_sum;
  out.rms_residual_mm =
      n > 0.0 ? std::sqrt(residual_sq / n) : std::numeric_limits<double>::infinity();
  out.rms_normal_error_deg = n > 0.0 ? rad_to_deg(std::sqrt(normal_error_sq / n))
                                     : std::numeric_limits<double>::infinity();
  // Beyond curve_ahead_mm past the newest sample the profile goes on along its tangent.
  const double s_curve = s_max + std::max(0.0, curve_ahead_mm);
  if (ahead_mm > s_curve) {
    out.slope = slope(s_curve);
    out.height_mm = height(s_curve) + out.slope * (ahead_mm - s_curve);
  } else {
    out.height_mm = height(ahead_mm);
    out.slope = slope(ahead_mm);
  }
  // Curvature of the profile, the larger of its values at the newest sample and ahead.
  const auto curvature = [&](double s) {
    const double u = s / scale;
    const double h2 = (2.0 * x(2) + 6.0 * x(3) * u) / (scale * scale);
    const double h1 = slope(s);
    return std::abs(h2) / std::pow(1.0 + h1 * h1, 1.5);
  };
  out.curvature_newest_per_mm = curvature(s_max);
  out.curvature_per_mm =
      std::max(out.curvature_newest_per_mm, curvature(std::min(ahead_mm, s_curve)));
  {
    const double u = s_max / scale, h1 = slope(s_max);
    out.curvature_newest_signed_per_mm =
        (2.0 * x(2) + 6.0 * x(3) * u) / (scale * scale) / std::pow(1.0 + h1 * h1, 1.5);
  }
  out.point_mm = from_mm + ahead_mm * travel + out.height_mm * up;
  // The normal of h(s) along the travel, tilted across it as the samples are on average.
  const Vec3 along = (up - out.slope * travel).normalized();
  const Vec3 across = n > 0.0 ? Vec3(across_sum / n) : Vec3::Zero();
  out.normal = (along * std::sqrt(std::max(0.0, 1.0 - across.squaredNorm())) + across).normalized();
  if (out.rms_residual_mm > limits_.max_rms_residual_mm) {
    out.status = SurfaceFitStatus::poor_heights;
  } else if (out.rms_normal_error_deg > limits_.max_rms_normal_error_deg) {
    out.status = SurfaceFitStatus::inconsistent_normals;
  } else if (ahead_mm - s_max > limits_.max_extrapolation * out.span_mm) {
    out.status = SurfaceFitStatus::too_far_ahead;
  } else {
    out.status = SurfaceFitStatus::ok;
  }
  return out;
}

}  // namespace contourd::prediction
