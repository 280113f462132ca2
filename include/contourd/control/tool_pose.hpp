#pragma once
// Where a command's step takes the tool, computed on the PC: what the RAPID socket module does on
// the robot (redefine the TCP to L_mid + dz, then RelTool), for a robot interface that takes
// absolute poses of one fixed tool (EGM, whose tool's TCP is at L_mid). Pure math on fixed-size
// types; the conventions are conventions.hpp's.
//
// With F the fixed tool's pose (TCP at L_mid) and V = F * T(0, 0, dz) the pose of the TCP at
// L_mid + dz, the socket module moves V' = V * T(ddx, ddy, ddz) * Rx(dtheta_x) * Ry(dtheta_y)
// and the fixed tool follows as F' = V' * T(0, 0, -dz):
//   F' = F * T(0, 0, dz) * T(ddx, ddy, ddz) * Rx(dtheta_x) * Ry(dtheta_y) * T(0, 0, -dz).
// So the step turns about the plate pivot, not about the fixed TCP.
#include <Eigen/Geometry>

#include "contourd/control/conventions.hpp"

namespace contourd::control {

/// A tool pose in the robot's base frame: TCP position (mm) and orientation (unit quaternion,
/// w = RAPID's q1 = EGM's u0).
struct ToolPose {
  Vec3 pos_mm = Vec3::Zero();
  Eigen::Quaterniond orient = Eigen::Quaterniond::Identity();
};

/// One step of the 6-value command in the tool frame (conventions.hpp, "Corrections").
struct ToolStep {
  double dz_mm = 0;  ///< the measured extension: the pivot sits dz beyond the fixed TCP
  Vec3 d_mm = Vec3::Zero();
  double dtheta_x_deg = 0, dtheta_y_deg = 0;
};

/// The fixed tool's pose after `step` (formula above); the quaternion is renormalised, so that
/// rounding does not accumulate over thousands of steps.
ToolPose apply_step(const ToolPose& fixed, const ToolStep& step);

/// Euler ZYX angles in degrees (ez, ey, ex) of a rotation, RAPID EulerZYX: R = Rz Ry Rx, with ey
/// in [-90, 90]; at ey = ±90 (gimbal lock) ex is 0 and ez carries the whole turn.
Vec3 euler_zyx_deg(const Eigen::Quaterniond& q);

}  // namespace contourd::control
