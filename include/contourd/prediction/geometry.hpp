#pragma once
// The predictive model works in the control law's frames, signs and rotation order
// (control/conventions.hpp, the one place they are written down); this names them in the
// prediction room, so that its code and tests read as the law's do.
#include "contourd/control/conventions.hpp"

namespace contourd::prediction {

using control::Mat3;
using control::Vec3;

using control::deg_to_rad;
using control::from_euler_zyx_deg;
using control::plate_orientation;
using control::rad_to_deg;
using control::rot_x;
using control::rot_y;
using control::rot_z;
using control::tool_axis;
using control::tool_rotation;

}  // namespace contourd::prediction
