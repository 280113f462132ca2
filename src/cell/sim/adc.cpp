#include "contourd/cell/sim/adc.hpp"

#include <algorithm>
#include <cmath>

namespace contourd::cell {

Adc::Adc(const SensorParams& params, std::uint64_t seed) : params_(params), rng_(seed, 2) {}

int Adc::to_counts(const AdcChannelParams& c, double value, double noise_counts) const {
  const double mV = c.mid_mV + c.mV_per_unit * value;
  const double counts = std::round(mV / params_.scale_mV() + noise_counts);
  return static_cast<int>(std::clamp(counts, 0.0, static_cast<double>(params_.max_count())));
}

AdcCounts Adc::sample(const JointPositions& j) {
  const double sigma = params_.noise_counts_rms;
  AdcCounts a;
  a.raw[0] = to_counts(params_.dz, j.dz_mm, sigma * rng_.gaussian());
  a.raw[1] = to_counts(params_.theta_x, j.theta_x_deg, sigma * rng_.gaussian());
  a.raw[2] = to_counts(params_.theta_y, j.theta_y_deg, sigma * rng_.gaussian());
  return a;
}

AdcCounts Adc::noiseless(const JointPositions& j) const {
  return {{to_counts(params_.dz, j.dz_mm, 0.0), to_counts(params_.theta_x, j.theta_x_deg, 0.0),
           to_counts(params_.theta_y, j.theta_y_deg, 0.0)}};
}

std::array<std::array<double, 2>, 2> calibration_points(const AdcChannelParams& c, double range) {
  return {{{c.mid_mV - c.mV_per_unit * range, -range}, {c.mid_mV + c.mV_per_unit * range, range}}};
}

}  // namespace contourd::cell
