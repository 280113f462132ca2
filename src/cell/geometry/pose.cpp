#include "contourd/cell/geometry/pose.hpp"

#include <algorithm>
#include <cmath>

namespace contourd::cell {
namespace {

/// Below this cos(ey) EulerZYX is at its gimbal lock: ez and ex are no longer separable (and
/// atan2 of the tiny terms would return rounding noise). About sqrt(machine epsilon): there the
/// error of splitting them and of putting all in ez are both about 1e-8 rad.
constexpr double gimbal_lock_cos = 1e-8;

/// Above this cosine of half the angle between two orientations slerp is the straight chord
/// (sin of the angle would divide by almost nothing).
constexpr double slerp_chord_cos = 1.0 - 1e-12;

Vec3 vector_part(const Orient& q) { return Vec3(q.q2, q.q3, q.q4); }

}  // namespace

Orient orient_about(Axis axis, double angle_deg) {
  const double half = 0.5 * deg_to_rad(angle_deg);
  const double c = std::cos(half), s = std::sin(half);
  switch (axis) {
    case Axis::x:
      return {c, s, 0.0, 0.0};
    case Axis::y:
      return {c, 0.0, s, 0.0};
    case Axis::z:
      return {c, 0.0, 0.0, s};
  }
  return {};
}

Orient orient_mult(const Orient& a, const Orient& b) {
  // Hamilton product, scalar first: (a1 b1 - a.b, a1 b + b1 a + a x b).
  return {a.q1 * b.q1 - a.q2 * b.q2 - a.q3 * b.q3 - a.q4 * b.q4,
          a.q1 * b.q2 + a.q2 * b.q1 + a.q3 * b.q4 - a.q4 * b.q3,
          a.q1 * b.q3 - a.q2 * b.q4 + a.q3 * b.q1 + a.q4 * b.q2,
          a.q1 * b.q4 + a.q2 * b.q3 - a.q3 * b.q2 + a.q4 * b.q1};
}

Orient orient_inv(const Orient& q) { return {q.q1, -q.q2, -q.q3, -q.q4}; }

Orient n_orient(const Orient& q) {
  const double n = std::sqrt(q.q1 * q.q1 + q.q2 * q.q2 + q.q3 * q.q3 + q.q4 * q.q4);
  return {q.q1 / n, q.q2 / n, q.q3 / n, q.q4 / n};
}

Vec3 rotate(const Orient& q, const Vec3& v) {
  // q v q*, for a unit q with vector part u: v + q1 t + u x t, t = 2 u x v.
  const Vec3 u = vector_part(q);
  const Vec3 t = 2.0 * u.cross(v);
  return v + q.q1 * t + u.cross(t);
}

Mat3 rotation_matrix(const Orient& q) {
  Mat3 r;
  r.col(0) = rotate(q, Vec3::UnitX());
  r.col(1) = rotate(q, Vec3::UnitY());
  r.col(2) = rotate(q, Vec3::UnitZ());
  return r;
}

Orient orient_zyx(double z_deg, double y_deg, double x_deg) {
  return orient_mult(orient_mult(orient_about(Axis::z, z_deg), orient_about(Axis::y, y_deg)),
                     orient_about(Axis::x, x_deg));
}

EulerZyxDeg euler_zyx(const Orient& rot) {
  // The turned frame's x axis is Rz(ez) Ry(ey) (1, 0, 0) = (cy cz, cy sz, -sy); its y and z axes
  // have z components cy sx and cy cx. From the quaternion (rotate() of the unit vectors):
  const double w = rot.q1, x = rot.q2, y = rot.q3, z = rot.q4;
  const double x_axis_x = 1.0 - 2.0 * (y * y + z * z);
  const double x_axis_y = 2.0 * (x * y + w * z);
  const double x_axis_z = 2.0 * (x * z - w * y);
  const double cos_ey = std::hypot(x_axis_x, x_axis_y);
  EulerZyxDeg e;
  e.ey = rad_to_deg(std::atan2(-x_axis_z, cos_ey));
  if (cos_ey > gimbal_lock_cos) {
    const double y_axis_z = 2.0 * (y * z + w * x);
    const double z_axis_z = 1.0 - 2.0 * (x * x + y * y);
    e.ez = rad_to_deg(std::atan2(x_axis_y, x_axis_x));
    e.ex = rad_to_deg(std::atan2(y_axis_z, z_axis_z));
  } else {
    // ey = +-90: the y axis is (-sin(ez -+ ex), cos(ez -+ ex), 0), the one angle that is
    // defined; ex = 0 puts it all in ez.
    const double y_axis_x = 2.0 * (x * y - w * z);
    const double y_axis_y = 1.0 - 2.0 * (x * x + z * z);
    e.ez = rad_to_deg(std::atan2(-y_axis_x, y_axis_y));
    e.ex = 0.0;
  }
  return e;
}

double euler_zyx(Axis axis, const Orient& rot) {
  const EulerZyxDeg e = euler_zyx(rot);
  switch (axis) {
    case Axis::x:
      return e.ex;
    case Axis::y:
      return e.ey;
    case Axis::z:
      return e.ez;
  }
  return 0.0;
}

Pose pose_mult(const Pose& pose1, const Pose& pose2) {
  return {pose1.trans + rotate(pose1.rot, pose2.trans),
          n_orient(orient_mult(pose1.rot, pose2.rot))};
}

Pose pose_inv(const Pose& pose) {
  const Orient inv = orient_inv(pose.rot);
  return {-rotate(inv, pose.trans), inv};
}

Vec3 pose_vect(const Pose& pose, const Vec3& pos) { return pose.trans + rotate(pose.rot, pos); }

Pose rel_tool(const Pose& point, double dx_mm, double dy_mm, double dz_mm,
              const ToolRotation& rotation) {
  // About the tool x axis, then the new y, then the new z: each turn about the axes the previous
  // one left, so the quaternions multiply on the right in that order.
  const Orient turn = orient_mult(
      orient_mult(orient_about(Axis::x, rotation.rx_deg), orient_about(Axis::y, rotation.ry_deg)),
      orient_about(Axis::z, rotation.rz_deg));
  return pose_mult(point, Pose{Vec3(dx_mm, dy_mm, dz_mm), turn});
}

Pose tool_frame(double tcp_z_mm) { return {Vec3(0.0, 0.0, tcp_z_mm), Orient{}}; }

Orient slerp(const Orient& a, const Orient& b, double s) {
  double cos_half = a.q1 * b.q1 + a.q2 * b.q2 + a.q3 * b.q3 + a.q4 * b.q4;
  // q and -q are one rotation: go towards the b on a's side, the shorter way.
  const double sign_b = cos_half < 0.0 ? -1.0 : 1.0;
  cos_half = std::abs(cos_half);
  double wa = 1.0 - s, wb = s;
  if (cos_half < slerp_chord_cos) {
    const double half = std::acos(std::min(cos_half, 1.0));
    const double sin_half = std::sin(half);
    wa = std::sin((1.0 - s) * half) / sin_half;
    wb = std::sin(s * half) / sin_half;
  }
  wb *= sign_b;
  return n_orient(
      {wa * a.q1 + wb * b.q1, wa * a.q2 + wb * b.q2, wa * a.q3 + wb * b.q3, wa * a.q4 + wb * b.q4});
}

Pose interpolate(const Pose& a, const Pose& b, double s) {
  return {a.trans + s * (b.trans - a.trans), slerp(a.rot, b.rot, s)};
}

}  // namespace contourd::cell
