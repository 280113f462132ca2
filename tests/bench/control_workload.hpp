#pragma once
// The workload of one control cycle that the benchmark (control_cycle_bench) and the
// instruction count (control_cycle_count) both measure: the same gains and the same varying
// inputs, so that their numbers describe the same work.
#include <cmath>

#include "contourd/control/control_law.hpp"

namespace contourd::bench {

inline constexpr double workload_period_s = 0.004;

inline control::AxisGains workload_gains() {
  control::AxisGains g;
  for (control::PidParams* k : {&g.dz, &g.theta_x, &g.theta_y}) {
    k->P = 0.3;
    k->I = 0.05;
    k->D = 0.01;
    k->derivative_filter_s = 0.05;
    k->integral_limit = 1.0;
    k->output_limit = 2.0;
  }
  return g;
}

/// Inputs at time t: a deflected stick with the button held on a moving, tilting surface, so
/// that nothing is constant-folded and every branch of the law runs.
inline control::ControlInput workload_inputs(double t) {
  return control::ControlInput{0.7,
                               0.3 * std::sin(t),
                               true,
                               2.0 * std::sin(3 * t),
                               5.0 * std::cos(2 * t),
                               -3.0 * std::sin(t),
                               {}};
}

}  // namespace contourd::bench
