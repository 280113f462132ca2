#include "mjcf.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace contourd::cell {
namespace {

constexpr double mm = 1e-3;

}  // namespace

HfieldPlacement place_hfield(const HeightGrid& grid) {
  const auto [lo, hi] = std::minmax_element(grid.z_mm.begin(), grid.z_mm.end());
  HfieldPlacement p;
  p.half_x_m = 0.5 * (grid.ncol - 1) * grid.dx_mm * mm;
  p.half_y_m = 0.5 * (grid.nrow - 1) * grid.dy_mm * mm;
  p.center_x_m = grid.x0_mm * mm + p.half_x_m;
  p.center_y_m = grid.y0_mm * mm + p.half_y_m;
  p.z_min_m = *lo * mm;
  // A flat surface still needs a positive elevation scale; its data are then all 0.
  p.elevation_m = std::max(*hi - *lo, 1.0) * mm;
  p.base_m = 0.02;
  return p;
}

std::string build_mjcf(const ToolParams& tool, const PhysicsParams& physics, const HeightGrid& grid,
                       const HfieldPlacement& hf) {
  const double deg = std::numbers::pi / 180.0;
  const double half_l = 0.5 * tool.plate_length_mm * mm;
  const double half_w = 0.5 * tool.plate_width_mm * mm;
  const double thick = tool.plate_thickness_mm * mm;
  const double range = tool.angle_range_deg * deg;
  const double tc = physics.contact_time_constant_s;
  const double tl = physics.limit_time_constant_s;
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco model=\"contour-cell\">\n"
    << "  <compiler autolimits=\"true\" angle=\"radian\"/>\n"
    // Elliptic friction cones: with MuJoCo's default pyramids the plate's four corner contacts
    // chatter as soon as the tool turns on flat ground, MuJoCo's own box on a plane alike
    // (PlateStatics.TurningTheToolAboutThePivotLeavesThePlateFlatAndPressed).
    << "  <option timestep=\"" << physics.timestep_s << "\" cone=\"elliptic\"/>\n"
    << "  <default>\n"
    << "    <geom solref=\"" << tc << " 1\" solimp=\"0.95 0.99 0.0005\" friction=\""
    << tool.friction << " 0.005 0.0001\"/>\n"
    << "    <joint solreflimit=\"" << tl << " 1\" solimplimit=\"0.95 0.99 0.0005\"/>\n"
    << "  </default>\n"
    << "  <asset>\n"
    << "    <hfield name=\"surface\" nrow=\"" << grid.nrow << "\" ncol=\"" << grid.ncol
    << "\" size=\"" << hf.half_x_m << ' ' << hf.half_y_m << ' ' << hf.elevation_m << ' '
    << hf.base_m << "\"/>\n"
    << "  </asset>\n"
    << "  <worldbody>\n"
    << "    <geom name=\"surface\" type=\"hfield\" hfield=\"surface\" pos=\"" << hf.center_x_m
    << ' ' << hf.center_y_m << ' ' << hf.z_min_m
    << "\"/>\n"
    // The flange: a free body whose pose and velocity the robot's executed motion prescribes
    // every step (tool_physics.cpp), heavy enough that the tool's forces do not move it within a
    // step. (A mocap body would be teleported without velocity: every step of a turning tool
    // would then kick the plate on the ground.)
    << "    <body name=\"flange\">\n"
    << "      <freejoint name=\"flange\"/>\n"
    << "      <inertial pos=\"0 0 0\" mass=\"" << flange_mass_kg << "\" diaginertia=\""
    << flange_inertia_kg_m2 << ' ' << flange_inertia_kg_m2 << ' ' << flange_inertia_kg_m2
    << "\"/>\n"
    << "      <body name=\"shaft\" pos=\"0 0 " << tool.l_mid_mm * mm << "\">\n"
    << "        <joint name=\"dz\" type=\"slide\" axis=\"0 0 1\" range=\"" << -tool.stroke_mm * mm
    << ' ' << tool.stroke_mm * mm << "\" damping=\"" << tool.slide_damping_N_s_per_m << "\"/>\n"
    << "        <inertial pos=\"0 0 0\" mass=\"" << tool.moving_mass_kg
    << "\" diaginertia=\"1e-4 1e-4 1e-4\"/>\n"
    << "        <body name=\"gimbal\">\n"
    << "          <joint name=\"theta_x\" type=\"hinge\" axis=\"1 0 0\" range=\"" << -range << ' '
    << range << "\" stiffness=\"" << tool.hinge_stiffness_Nm_per_rad << "\" damping=\""
    << tool.hinge_damping_Nm_s_per_rad << "\" armature=\"1e-5\"/>\n"
    << "          <inertial pos=\"0 0 0\" mass=\"0.005\" diaginertia=\"1e-6 1e-6 1e-6\"/>\n"
    << "          <body name=\"plate\">\n"
    << "            <joint name=\"theta_y\" type=\"hinge\" axis=\"0 1 0\" range=\"" << -range << ' '
    << range << "\" stiffness=\"" << tool.hinge_stiffness_Nm_per_rad << "\" damping=\""
    << tool.hinge_damping_Nm_s_per_rad << "\" armature=\"1e-5\"/>\n"
    << "            <geom name=\"plate\" type=\"box\" size=\"" << half_l << ' ' << half_w << ' '
    << 0.5 * thick << "\" pos=\"0 0 " << 0.5 * thick << "\" mass=\"" << tool.plate_mass_kg
    << "\"/>\n";
  x << "          </body>\n"
    << "        </body>\n"
    << "      </body>\n"
    << "    </body>\n"
    << "  </worldbody>\n"
    << "  <actuator>\n"
    << "    <motor name=\"pneumatic\" joint=\"dz\" gear=\"1\" ctrlrange=\"0 " << 2.0 * tool.force_N
    << "\"/>\n"
    << "  </actuator>\n"
    << "</mujoco>\n";
  return x.str();
}

}  // namespace contourd::cell
