#pragma once
// The MuJoCo model of the tool and the surface, written as MJCF text at run time from the tool
// parameters and the surface's height grid (MuJoCo units: m, kg, s, rad):
//   world
//   ├─ surface   height field geom; elevations are filled into hfield_data after loading
//   └─ flange    free body, its pose and velocity prescribed every step by the robot's executed
//                flange pose (tool z towards the surface); heavy, so that within a step the
//                tool's forces do not move it
//      └─ shaft  slide joint "dz" along tool z (+-stroke, origin at mid stroke = the TCP L_mid),
//         │      pushed out by the constant-force actuator "pneumatic"
//         └─ gimbal   hinge "theta_x" about tool x (+-range, light spring)
//            └─ plate hinge "theta_y" about the new y (+-range, light spring); a box below the
//                     pivot whose face touches the surface (plate_collision.hpp: its own entry
//                     in MuJoCo's collision table)
// The joint order (x, then y) turns the plate about the tool x axis, then about the new y axis.
#include <string>

#include "contourd/cell/sim/cell_params.hpp"
#include "contourd/cell/sim/surface.hpp"

namespace contourd::cell {

/// The flange body: far heavier than the tool (0.3 kg), so that its free joint moves as the
/// robot prescribes and the tool's reaction changes its velocity by less than 1e-6 of the
/// tool's in a step.
constexpr double flange_mass_kg = 1.0e6;
constexpr double flange_inertia_kg_m2 = 1.0e4;

/// Where the height field sits: MuJoCo scales hfield_data (0..1) by elevation_m above z_min_m.
struct HfieldPlacement {
  double center_x_m = 0, center_y_m = 0, z_min_m = 0;
  double half_x_m = 0, half_y_m = 0, elevation_m = 0, base_m = 0;
};

HfieldPlacement place_hfield(const HeightGrid& grid);

/// The model text. Names used by the physics: geoms "surface", "plate", bodies "flange",
/// "shaft", "plate", joints "flange" (free), "dz", "theta_x", "theta_y", actuator "pneumatic".
std::string build_mjcf(const ToolParams& tool, const PhysicsParams& physics, const HeightGrid& grid,
                       const HfieldPlacement& placement);

}  // namespace contourd::cell
