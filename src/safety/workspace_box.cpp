#include "workspace_box.hpp"

#include <algorithm>

#include "contourd/control/conventions.hpp"

namespace contourd::safety {

WorkspaceBox::WorkspaceBox(const CommandLimits& limits)
    : min_mm_(limits.workspace_x_mm[0], limits.workspace_y_mm[0], limits.workspace_z_mm[0]),
      max_mm_(limits.workspace_x_mm[1], limits.workspace_y_mm[1], limits.workspace_z_mm[1]) {}

double WorkspaceBox::outside_by(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d below = (min_mm_ - p).cwiseMax(0.0);
  const Eigen::Vector3d above = (p - max_mm_).cwiseMax(0.0);
  return (below + above).norm();
}

bool WorkspaceBox::admit(protocol::CommandFrame& frame) {
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.translation() = Eigen::Vector3d(frame.ddx_mm, frame.ddy_mm, frame.ddz_mm);
  step.linear() = control::tool_rotation(frame.dtheta_x_deg, frame.dtheta_y_deg);
  const Eigen::Isometry3d next = pose_ * step;
  const double now_out = outside_by(pose_.translation());
  const double next_out = outside_by(next.translation());
  if (next_out == 0.0 || next_out < now_out) {
    pose_ = next;
    return true;
  }
  // From inside, the step goes as far as the box's face (the largest fraction of its translation
  // that stays inside: the box is convex), so that the tool stops at the face and not up to one
  // step short of it; from outside, no translation.
  double fraction = 0.0;
  if (now_out == 0.0) {
    const Eigen::Vector3d from = pose_.translation();
    const Eigen::Vector3d move = next.translation() - from;
    fraction = 1.0;
    for (int i = 0; i < 3; ++i) {
      if (from[i] + move[i] > max_mm_[i])
        fraction = std::min(fraction, (max_mm_[i] - from[i]) / move[i]);
      if (from[i] + move[i] < min_mm_[i])
        fraction = std::min(fraction, (min_mm_[i] - from[i]) / move[i]);
    }
    fraction = std::clamp(fraction, 0.0, 1.0);
  }
  frame.ddx_mm = static_cast<float>(frame.ddx_mm * fraction);
  frame.ddy_mm = static_cast<float>(frame.ddy_mm * fraction);
  frame.ddz_mm = static_cast<float>(frame.ddz_mm * fraction);
  step.translation() = Eigen::Vector3d(frame.ddx_mm, frame.ddy_mm, frame.ddz_mm);
  pose_ = pose_ * step;
  return false;
}

}  // namespace contourd::safety
