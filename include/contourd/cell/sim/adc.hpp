#pragma once
// The tool's potentiometers on a 12-bit ADC: joint position -> millivolts through each channel's
// linear map (mid_mV + mV_per_unit * value), plus seeded Gaussian noise, quantised to counts
// (rounded, clipped to 0..2^bits-1). The daemon recovers the value with the two-point calibration
// that calibration_points() prints.
#include <array>
#include <cstdint>

#include "contourd/cell/sim/cell_params.hpp"
#include "contourd/cell/sim/rng.hpp"
#include "contourd/cell/sim/tool_physics.hpp"

namespace contourd::cell {

struct AdcCounts {
  std::array<int, 3> raw{};  ///< dz, theta_x, theta_y
};

class Adc {
 public:
  Adc(const SensorParams& params, std::uint64_t seed);
  AdcCounts sample(const JointPositions& joints);
  /// Counts without noise (the expected value a test can compute by hand).
  AdcCounts noiseless(const JointPositions& joints) const;

 private:
  int to_counts(const AdcChannelParams& c, double value, double noise_counts) const;

  SensorParams params_;
  Rng rng_;
};

/// Two [mV, value] points of channel `c` at value = -range and +range: what the daemon's
/// sensors.channels.<axis>.calibration needs.
std::array<std::array<double, 2>, 2> calibration_points(const AdcChannelParams& c, double range);

}  // namespace contourd::cell
