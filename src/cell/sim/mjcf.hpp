#pragma once
// The MuJoCo model of the tool and the surface, written as MJCF text at run time from the tool
// parameters and the surface's height grid (MuJoCo units: m, kg, s, rad):
//   world
//   ├─ surface   height field geom; elevations are filled into hfield_data after loading
//   └─ flange    mocap body, driven by the robot's executed flange pose (tool z towards the
//   surface)
//      └─ shaft  slide joint "dz" along tool z (+-stroke, origin at mid stroke = the TCP L_mid),
//         │      pushed out by the constant-force actuator "pneumatic"
//         └─ gimbal   hinge "theta_x" about tool x (+-range, light spring)
//            └─ plate hinge "theta_y" about the new y (+-range, light spring); a box below the
//                     pivot, touching the surface through a 3 x 3 grid of small spheres on its
//                     face (MuJoCo's box-heightfield pair makes spurious side-wall contacts at
//                     cell edges; spheres do not)
// The joint order (x, then y) turns the plate about the tool x axis, then about the new y axis.
#include <string>

#include "contourd/cell/sim/cell_params.hpp"
#include "contourd/cell/sim/surface.hpp"

namespace contourd::cell {

/// Where the height field sits: MuJoCo scales hfield_data (0..1) by elevation_m above z_min_m.
struct HfieldPlacement {
  double center_x_m = 0, center_y_m = 0, z_min_m = 0;
  double half_x_m = 0, half_y_m = 0, elevation_m = 0, base_m = 0;
};

HfieldPlacement place_hfield(const HeightGrid& grid);

/// The model text. Names used by the physics: geoms "surface", "contact_K" (K = 0..8), bodies
/// "flange", "shaft", "plate", joints "dz", "theta_x", "theta_y", actuator "pneumatic".
std::string build_mjcf(const ToolParams& tool, const PhysicsParams& physics, const HeightGrid& grid,
                       const HfieldPlacement& placement);

}  // namespace contourd::cell
