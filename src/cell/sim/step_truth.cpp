#include "contourd/cell/sim/step_truth.hpp"

#include <algorithm>

namespace contourd::cell {

void TruthSpan::add(const StepTruth& s) {
  ++steps;
  contact_steps += s.contact ? 1 : 0;
  in_range_steps += s.in_range ? 1 : 0;
  flat_steps += s.plate_angle_deg <= flat_limit_deg ? 1 : 0;
  extension_min_mm = std::min(extension_min_mm, s.extension_mm);
  extension_max_mm = std::max(extension_max_mm, s.extension_mm);
  theta_x_min_deg = std::min(theta_x_min_deg, s.theta_x_deg);
  theta_x_max_deg = std::max(theta_x_max_deg, s.theta_x_deg);
  theta_y_min_deg = std::min(theta_y_min_deg, s.theta_y_deg);
  theta_y_max_deg = std::max(theta_y_max_deg, s.theta_y_deg);
  plate_angle_max_deg = std::max(plate_angle_max_deg, s.plate_angle_deg);
  tool_angle_max_deg = std::max(tool_angle_max_deg, s.tool_angle_deg);
  sum_sq_extension += s.extension_mm * s.extension_mm;
  sum_sq_theta_x += s.theta_x_deg * s.theta_x_deg;
  sum_sq_theta_y += s.theta_y_deg * s.theta_y_deg;
  sum_sq_plate_angle += s.plate_angle_deg * s.plate_angle_deg;
  sum_sq_tool_angle += s.tool_angle_deg * s.tool_angle_deg;
}

}  // namespace contourd::cell
