#include "contourd/prediction/planner_track.hpp"

#include <cmath>

namespace contourd::prediction {

void PlannerTrack::add(const ChainPose& pose, double t_s) {
  if (!std::isfinite(t_s) || (count_ > 0 && !(t_s > from_newest(0).t_s))) return;
  entries_[head_] = Entry{pose, t_s};
  head_ = (head_ + 1) % capacity;
  if (count_ < capacity) ++count_;
}

bool PlannerTrack::at(double t_s, double ahead_s, ChainPose& out) const {
  double turn_deg_s = 0.0;
  return at(t_s, ahead_s, out, turn_deg_s);
}

bool PlannerTrack::at(double t_s, double ahead_s, ChainPose& out, double& turn_deg_s) const {
  turn_deg_s = 0.0;
  if (count_ == 0 || !std::isfinite(t_s)) return false;
  const Entry& newest = from_newest(0);
  if (t_s > newest.t_s + ahead_s) return false;
  if (t_s == newest.t_s) {
    out = newest.pose;
    return true;
  }
  if (count_ == 1) return false;  // nothing to interpolate or carry on
  // The pair around t_s; beyond the newest, the newest pair carried on (a short extrapolation).
  std::size_t k = 1;
  while (k < count_ && t_s < from_newest(k).t_s) ++k;
  if (k == count_) return false;
  const Entry& before = from_newest(k);
  const Entry& after = from_newest(k - 1);
  const double f = (t_s - before.t_s) / (after.t_s - before.t_s);
  out.mid_mm = before.pose.mid_mm + f * (after.pose.mid_mm - before.pose.mid_mm);
  const Eigen::Quaterniond q0(before.pose.rot), q1(after.pose.rot);
  out.rot = q0.slerp(f, q1).toRotationMatrix();
  turn_deg_s = rad_to_deg(q0.angularDistance(q1)) / (after.t_s - before.t_s);
  return true;
}

}  // namespace contourd::prediction
