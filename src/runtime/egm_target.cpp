#include "contourd/runtime/egm_target.hpp"

#include "contourd/control/tool_pose.hpp"

namespace contourd::runtime {
namespace {

Eigen::Quaterniond to_eigen(const protocol::egm::Quaternion& q) {
  return Eigen::Quaterniond(q.u0, q.u1, q.u2, q.u3);
}

}  // namespace

io::EgmPose EgmTarget::step(const io::EgmPose& planned,
                            const protocol::CommandFrame& command) const {
  control::ToolPose fixed;
  fixed.pos_mm = control::Vec3(planned.pos.x, planned.pos.y, planned.pos.z);
  fixed.orient = to_eigen(planned.orient).normalized();
  control::ToolStep step;
  step.dz_mm = command.dz_mm;
  step.d_mm = control::Vec3(command.ddx_mm, command.ddy_mm, command.ddz_mm);
  step.dtheta_x_deg = command.dtheta_x_deg;
  step.dtheta_y_deg = command.dtheta_y_deg;
  const control::ToolPose next = control::apply_step(fixed, step);
  return io::EgmPose{{next.pos_mm.x(), next.pos_mm.y(), next.pos_mm.z()},
                     {next.orient.w(), next.orient.x(), next.orient.y(), next.orient.z()}};
}

std::array<double, 3> EgmTarget::euler_zyx_deg(const protocol::egm::Quaternion& q) const {
  const control::Vec3 e = control::euler_zyx_deg(to_eigen(q));
  return {e.x(), e.y(), e.z()};
}

}  // namespace contourd::runtime
