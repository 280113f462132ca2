#include "contourd/control/blind_horizon.hpp"

#include <algorithm>
#include <cmath>

namespace contourd::control {

double BlindHorizon::update(double error_ratio, double ahead_mm, double turn_deg_per_mm,
                            double dt_s) {
  if (!std::isfinite(error_ratio) || error_ratio > 1.0) {
    const double shrunk = std::isfinite(error_ratio) ? ahead_mm / error_ratio : 0.0;
    allowed_mm_ = std::min(allowed_mm_, shrunk);
  } else {
    allowed_mm_ += params_.horizon_growth_mm_s * dt_s;
  }
  allowed_mm_ = std::clamp(allowed_mm_, params_.horizon_min_mm, params_.horizon_max_mm);
  if (turn_deg_per_mm > 0.0) {
    return std::max(params_.horizon_min_mm,
                    std::min(allowed_mm_, params_.max_turn_deg / turn_deg_per_mm));
  }
  return allowed_mm_;
}

}  // namespace contourd::control
