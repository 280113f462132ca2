#include "contourd/prediction/command_chain.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace contourd::prediction {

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

Eigen::Matrix<double, 6, 1> pose_offset_mm(const ChainPose& a, const ChainPose& b) {
  const Eigen::AngleAxisd turn(a.rot.transpose() * b.rot);
  Eigen::Matrix<double, 6, 1> v;
  v.head<3>() = b.mid_mm - a.mid_mm;
  v.tail<3>() = turn_radius_mm * turn.angle() * turn.axis();
  return v;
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

double CommandChain::tool_dz_after(std::uint32_t seq) const {
  for (std::size_t i = count_; i-- > 0;) {
    if (entry(i).seq == seq) return entry(i).tool_dz_mm;
  }
  return start_tool_dz_mm_;
}

PathFix CommandChain::locate(const ChainPose& pose, double t_max_s, double min_step_mm,
                             double max_miss_mm, double t_from_s, double slack_mm) const {
  if (!started_) return PathFix{};
  // Piece i runs from target i - 1 (the start for i = 0) to target i: its offset, once.
  const auto from = [this](std::size_t i) -> const ChainPose& {
    return i == 0 ? start_pose_ : entry(i - 1).pose;
  };
  const auto from_t = [this](std::size_t i) { return i == 0 ? start_t_s_ : entry(i - 1).t_s; };
  std::array<Eigen::Matrix<double, 6, 1>, capacity> piece;
  std::array<bool, capacity + 1> moving{};  // moving[count_]: after the newest, nothing moves
  for (std::size_t i = 0; i < count_; ++i) {
    piece[i] = pose_offset_mm(from(i), entry(i).pose);
    moving[i] = piece[i].norm() >= min_step_mm;
  }
  // The nearest point of each piece that counts: a moving piece, within the miss, at a time in
  // [t_from_s, t_max_s], not at an end where the path stands still.
  std::array<PathFix, capacity> fixes{};
  double best_miss = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count_; ++i) {
    const double t0 = from_t(i), t1 = entry(i).t_s;
    if (!moving[i] || t1 < t_from_s || t0 > t_max_s) continue;
    // In the piece's start frame: the piece is the straight line from 0 to ab (small turns add
    // as rotation vectors), the pose the point ap.
    const Eigen::Matrix<double, 6, 1>& ab = piece[i];
    const Eigen::Matrix<double, 6, 1> ap = pose_offset_mm(from(i), pose);
    const double length = ab.norm();
    const double f = std::clamp(ap.dot(ab) / (length * length), 0.0, 1.0);
    const double miss = (f * ab - ap).norm();
    // Within a tenth of min_step_mm of an end counts as at it (the poses travel as floats).
    const double near_mm = 0.1 * min_step_mm;
    if (miss > max_miss_mm) continue;
    if (f * length <= near_mm && (i == 0 || !moving[i - 1])) continue;  // not left the start?
    if ((1.0 - f) * length <= near_mm && !moving[i + 1]) continue;      // waiting at the end?
    const double t = t0 + f * (t1 - t0);
    if (t > t_max_s || t < t_from_s) continue;
    fixes[i] = PathFix{true, t, miss};
    best_miss = std::min(best_miss, miss);
  }
  // Of the pieces within slack_mm of the nearest, the earliest.
  for (std::size_t i = 0; i < count_; ++i) {
    if (fixes[i].found && fixes[i].miss_mm <= best_miss + slack_mm) return fixes[i];
  }
  return PathFix{};
}

bool CommandChain::at_start(const ChainPose& pose, double min_step_mm, double near_mm,
                            double& leaves_t_s) const {
  if (!started_ || pose_offset_mm(start_pose_, pose).norm() > near_mm) return false;
  const ChainPose* before = &start_pose_;
  double t_before = start_t_s_;
  for (std::size_t i = 0; i < count_; ++i) {
    const Entry& e = entry(i);
    if (pose_offset_mm(*before, e.pose).norm() >= min_step_mm) {
      leaves_t_s = t_before;
      return true;
    }
    before = &e.pose;
    t_before = e.t_s;
  }
  return false;
}

}  // namespace contourd::prediction
