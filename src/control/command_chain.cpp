#include "contourd/control/command_chain.hpp"

#include <Eigen/Geometry>
#include <algorithm>

namespace contourd::control {

ChainPose apply_step(const ChainPose& from, const ChainStep& step) {
  if (!step.motion) return from;
  const Vec3 dz_axis(0.0, 0.0, step.dz_mm);
  const Vec3 tcp =
      from.mid_mm + from.rot * dz_axis + from.rot * Vec3(step.ddx_mm, step.ddy_mm, step.ddz_mm);
  ChainPose to;
  to.rot = from.rot * tool_rotation(step.dtheta_x_deg, step.dtheta_y_deg);
  to.mid_mm = tcp - to.rot * dz_axis;
  return to;
}

ChainPose pose_from_tcp(const Vec3& tcp_mm, const Mat3& rot, double tool_dz_mm) {
  return ChainPose{tcp_mm - rot * Vec3(0.0, 0.0, tool_dz_mm), rot};
}

void CommandChain::start(const ChainPose& pose, double t_s) {
  count_ = 0;
  started_ = true;
  start_pose_ = pose;
  start_t_s_ = t_s;
  start_tool_dz_mm_ = 0.0;
}

void CommandChain::sent(std::uint32_t seq, const ChainStep& step, double t_s) {
  if (!started_) return;
  const ChainPose& from = end();
  const double from_dz = count_ > 0 ? entry(count_ - 1).tool_dz_mm : start_tool_dz_mm_;
  if (count_ == capacity) {
    // The oldest entry becomes the start: the path before it is no longer kept.
    const Entry& oldest = entry(0);
    start_pose_ = oldest.pose;
    start_t_s_ = oldest.t_s;
    start_tool_dz_mm_ = oldest.tool_dz_mm;
    --count_;
  }
  Entry& e = entries_[head_];
  e.seq = seq;
  e.t_s = t_s;
  e.step = step;
  e.tool_dz_mm = step.motion ? step.dz_mm : from_dz;
  e.pose = apply_step(from, step);
  head_ = (head_ + 1) % capacity;
  ++count_;
}

bool CommandChain::anchor(std::uint32_t seq, const Vec3& tcp_mm, const Mat3& rot, double t_s) {
  for (std::size_t i = count_; i-- > 0;) {
    Entry& e = entry(i);
    if (e.seq != seq) continue;
    e.pose = pose_from_tcp(tcp_mm, rot, e.tool_dz_mm);
    // Keep the times in order: never before the previous command's.
    const double t_before = i > 0 ? entry(i - 1).t_s : start_t_s_;
    e.t_s = std::max(t_s, t_before);
    for (std::size_t j = i + 1; j < count_; ++j) {
      entry(j).pose = apply_step(entry(j - 1).pose, entry(j).step);
    }
    return true;
  }
  return false;
}

bool CommandChain::at(double t_s, ChainPose& out) const {
  if (!started_) return false;
  if (t_s < start_t_s_) {
    out = start_pose_;  // where the robot stood when the chain started (it was at rest)
    return true;
  }
  const ChainPose* before = &start_pose_;
  double t_before = start_t_s_;
  for (std::size_t i = 0; i < count_; ++i) {
    const Entry& e = entry(i);
    if (t_s <= e.t_s) {
      const double span = e.t_s - t_before;
      const double f = span > 0.0 ? std::clamp((t_s - t_before) / span, 0.0, 1.0) : 1.0;
      out.mid_mm = before->mid_mm + f * (e.pose.mid_mm - before->mid_mm);
      const Eigen::Quaterniond q0(before->rot), q1(e.pose.rot);
      out.rot = q0.slerp(f, q1).toRotationMatrix();
      return true;
    }
    before = &e.pose;
    t_before = e.t_s;
  }
  out = *before;  // after the newest send: the newest target
  return true;
}

}  // namespace contourd::control
