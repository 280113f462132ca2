#include "contourd/control/tool_pose.hpp"

#include <algorithm>
#include <cmath>

namespace contourd::control {

ToolPose apply_step(const ToolPose& fixed, const ToolStep& step) {
  const Mat3 r = fixed.orient.toRotationMatrix();
  const Vec3 pivot_offset(0, 0, step.dz_mm);  // fixed TCP to plate pivot, tool frame
  const Mat3 turn = tool_rotation(step.dtheta_x_deg, step.dtheta_y_deg);
  ToolPose out;
  // F' position: F.pos + R (pivot_offset + d - turn * pivot_offset).
  out.pos_mm = fixed.pos_mm + r * (pivot_offset + step.d_mm - turn * pivot_offset);
  out.orient = Eigen::Quaterniond(r * turn).normalized();
  return out;
}

Vec3 euler_zyx_deg(const Eigen::Quaterniond& q) {
  const Mat3 r = q.normalized().toRotationMatrix();
  // R = Rz(ez) Ry(ey) Rx(ex): r(2,0) = -sin(ey).
  const double sy = std::clamp(-r(2, 0), -1.0, 1.0);
  const double ey = std::asin(sy);
  double ez = 0, ex = 0;
  if (std::abs(sy) < 1.0 - 1e-12) {
    ez = std::atan2(r(1, 0), r(0, 0));
    ex = std::atan2(r(2, 1), r(2, 2));
  } else {
    // Gimbal lock: only ez -/+ ex is defined; put it all in ez.
    ez = std::atan2(-r(0, 1), r(1, 1));
  }
  return Vec3(rad_to_deg(ez), rad_to_deg(ey), rad_to_deg(ex));
}

}  // namespace contourd::control
