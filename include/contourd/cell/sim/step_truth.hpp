#pragma once
// Ground truth judged at every physics step (1 ms), not only when the daemon samples: an excursion
// between two robot cycles counts. The cell adds each step to two spans, one since the last
// truth row (its extremes go into that row) and one for the whole run (summary figures).
#include <cstdint>
#include <limits>

namespace contourd::cell {

/// A plate face within this angle of the surface normal under it is flat on the surface (the
/// paper's claim: the faceplate stays normal to the surface).
constexpr double flat_limit_deg = 2.0;

/// What one physics step shows.
struct StepTruth {
  bool contact = false;   ///< touched within the contact window (cell.cpp)
  bool in_range = false;  ///< every joint more than the range margin inside its range
  double extension_mm = 0.0;
  double theta_x_deg = 0.0;
  double theta_y_deg = 0.0;
  double plate_angle_deg = 0.0;  ///< plate normal to the surface normal under the plate face
  /// The tool axis (flange z) to the surface normal where the plate touches (its centre of
  /// pressure; under the face centre when it does not touch): what the controller aligns.
  double tool_angle_deg = 0.0;
};

/// Counts, extremes and sums of squares over a span of physics steps.
struct TruthSpan {
  static constexpr double inf = std::numeric_limits<double>::infinity();
  std::uint64_t steps = 0;
  std::uint64_t contact_steps = 0;
  std::uint64_t in_range_steps = 0;
  std::uint64_t flat_steps = 0;  ///< plate_angle_deg <= flat_limit_deg
  double extension_min_mm = inf, extension_max_mm = -inf;
  double theta_x_min_deg = inf, theta_x_max_deg = -inf;
  double theta_y_min_deg = inf, theta_y_max_deg = -inf;
  double plate_angle_max_deg = 0.0;
  double tool_angle_max_deg = 0.0;
  double sum_sq_extension = 0.0, sum_sq_theta_x = 0.0, sum_sq_theta_y = 0.0;
  double sum_sq_plate_angle = 0.0, sum_sq_tool_angle = 0.0;

  void add(const StepTruth& s);
};

}  // namespace contourd::cell
