#pragma once
// The robot controller's poses, written from ABB's RAPID reference manual (data types orient and
// pose, functions PoseMult, PoseInv, PoseVect, OrientZYX, EulerZYX, NOrient, RelTool), not from
// contourd's conventions: the cell is the daemon's independent judge (README.md).
//
//   orient   a unit quaternion [q1, q2, q3, q4], q1 the scalar part; [1, 0, 0, 0] is no rotation.
//            The rotated frame's axes, expressed in the reference frame, are the columns of its
//            rotation matrix (manual, orient, "What is a quaternion?").
//   pose     trans (mm) and rot: a frame expressed in a reference frame; robtarget's trans and
//            rot are the TCP's pose in the base (work object) frame.
//   PoseMult(pose1, pose2)   pose1 is frame 1 in frame 0, pose2 frame 2 in frame 1: frame 2 in
//                            frame 0. PoseInv(pose1): frame 0 in frame 1. PoseVect(pose1, pos1):
//                            a vector given in frame 1, in frame 0.
//   OrientZYX(Zangle, Yangle, Xangle)   degrees: Rz(Zangle) Ry(Yangle) Rx(Xangle), i.e. about z,
//                            then about the new y, then about the new x.
//   EulerZYX(\X | \Y | \Z, Rotation)    one angle of that decomposition, degrees; ey in [-90, 90],
//                            ex and ez in [-180, 180].
//   RelTool(Point, Dx, Dy, Dz [\Rx] [\Ry] [\Rz])   Point displaced by (Dx, Dy, Dz) in its own tool
//                            frame, then turned about the displaced TCP: first about the tool x
//                            axis, then about the new y axis, then about the new z axis.
//
// Rotations are right-handed (a positive angle turns y towards z about x, z towards x about y,
// x towards y about z). MoveL interpolates the TCP linearly and the orientation by slerp.
#include "contourd/cell/geometry/geometry.hpp"

namespace contourd::cell {

/// RAPID orient: a rotation as a unit quaternion, q1 the scalar part.
struct Orient {
  double q1 = 1.0, q2 = 0.0, q3 = 0.0, q4 = 0.0;
};

/// RAPID pose (also the position and orientation of a robtarget): a frame in a reference frame.
struct Pose {
  Vec3 trans = Vec3::Zero();  ///< origin, mm
  Orient rot;                 ///< axes
};

enum class Axis { x, y, z };

/// The rotation by `angle_deg` about `axis` of the reference frame: [cos(a/2), sin(a/2) axis].
Orient orient_about(Axis axis, double angle_deg);
/// RAPID orient * orient: first `a`, then `b` about the axes `a` turned to.
Orient orient_mult(const Orient& a, const Orient& b);
/// The opposite rotation.
Orient orient_inv(const Orient& q);
/// RAPID NOrient: `q` scaled to unit length.
Orient n_orient(const Orient& q);
/// `v`, given in the frame `q` turns to, expressed in the reference frame.
Vec3 rotate(const Orient& q, const Vec3& v);
/// The rotation matrix of `q`: its columns are the turned frame's x, y and z axes.
Mat3 rotation_matrix(const Orient& q);

/// RAPID OrientZYX(Zangle, Yangle, Xangle), degrees.
Orient orient_zyx(double z_deg, double y_deg, double x_deg);

struct EulerZyxDeg {
  double ez = 0.0, ey = 0.0, ex = 0.0;
};
/// The three RAPID EulerZYX angles of `rot`: rot = OrientZYX(ez, ey, ex), ey in [-90, 90]. At
/// ey = +-90 only ez - ex (ey = 90) or ez + ex (ey = -90) is defined: it is all in ez, ex = 0.
EulerZyxDeg euler_zyx(const Orient& rot);
/// RAPID EulerZYX(\X | \Y | \Z, rot).
double euler_zyx(Axis axis, const Orient& rot);

/// RAPID PoseMult(pose1, pose2).
Pose pose_mult(const Pose& pose1, const Pose& pose2);
/// RAPID PoseInv(pose).
Pose pose_inv(const Pose& pose);
/// RAPID PoseVect(pose, pos).
Vec3 pose_vect(const Pose& pose, const Vec3& pos);

/// RelTool's optional rotations (\Rx, \Ry, \Rz), degrees; a rotation left out is 0.
struct ToolRotation {
  double rx_deg = 0.0;
  double ry_deg = 0.0;
  double rz_deg = 0.0;
};
/// RAPID RelTool(point, dx, dy, dz \Rx \Ry \Rz): the displacement and rotations in `point`'s own
/// tool frame, translation first, then x, new y, new z about the displaced TCP.
Pose rel_tool(const Pose& point, double dx_mm, double dy_mm, double dz_mm,
              const ToolRotation& rotation = {});

/// The contour tool's tframe relative to the flange: TCP at z = `tcp_z_mm`, rot [1, 0, 0, 0].
Pose tool_frame(double tcp_z_mm);

/// Spherical linear interpolation from `a` (s = 0) to `b` (s = 1) the shorter way round.
Orient slerp(const Orient& a, const Orient& b, double s);
/// A point of a MoveL from `a` to `b`, s in [0, 1]: trans linear, rot by slerp.
Pose interpolate(const Pose& a, const Pose& b, double s);

}  // namespace contourd::cell
