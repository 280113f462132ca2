#pragma once
// The virtual cell's own geometry vocabulary: vectors in mm in the robot base frame, angles in
// degrees where RAPID has them and radians inside the maths. The cell judges contourd, so it
// shares no geometry code with the daemon (only the wire bytes of contourd_protocol); its poses
// and rotations are in pose.hpp, written from ABB's RAPID reference manual.
#include <Eigen/Core>
#include <Eigen/Geometry>  // Vec3::cross
#include <numbers>

namespace contourd::cell {

using Vec3 = Eigen::Vector3d;
/// A 3 x 3 rotation matrix, only where a test needs one: poses carry quaternions (pose.hpp).
using Mat3 = Eigen::Matrix3d;

constexpr double deg_to_rad(double degrees) { return degrees * std::numbers::pi / 180.0; }
constexpr double rad_to_deg(double radians) { return radians * 180.0 / std::numbers::pi; }

}  // namespace contourd::cell
