// The plate's contact against closed-form statics (src/cell/README.md, "Tool and surface"): a flat
// rigid 40 x 40 mm plate on its gimbal, pressed by the pneumatic shaft onto convex and concave
// cylinders and sines, onto flat ground anywhere on a grid, and dragged over a crest. Each
// expected value is worked out here from the geometry and the tool's parameters, not taken from
// the cell's code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cell_fixture.hpp"
#include "contourd/cell/sim/tool_physics.hpp"

// A namespace of its own: the test executables build in unity batches.
namespace contourd::cell::contact_statics {
namespace {

constexpr double g_m_s2 = 9.81;

/// A tool pose: tool z (towards the surface) straight down, turned by `tilt_y_deg` about base y
/// and by `tilt_x_deg` about base x (OrientZYX(0, tilt_y, 180 - tilt_x)).
Orient tool_orient(double tilt_y_deg, double tilt_x_deg = 0.0) {
  return orient_zyx(0.0, tilt_y_deg, 180.0 - tilt_x_deg);
}

Vec3 tool_axis(const Orient& o) { return rotate(o, Vec3::UnitZ()); }

/// The flange that puts the plate pivot at `pivot` with the shaft at mid stroke.
Pose flange_for_pivot(const Vec3& pivot, const Orient& o, const ToolModel& model) {
  Pose flange;
  flange.rot = o;
  flange.trans = pivot - model.tool.l_mid_mm * tool_axis(o);
  return flange;
}

/// The plate angle as the cell's ground truth takes it: plate normal to the surface normal under
/// the centre of the plate's face.
double plate_angle_deg(const Surface& surface, const Pose& plate, const ToolModel& model) {
  const Vec3 face = pose_vect(plate, Vec3(0.0, 0.0, model.tool.plate_thickness_mm));
  const Vec3 plate_normal = rotate(plate.rot, Vec3::UnitZ());
  const Vec3 n = surface.normal(face.x(), face.y());
  return rad_to_deg(std::acos(std::clamp(plate_normal.dot(-n), -1.0, 1.0)));
}

struct Rest {
  JointPositions joints;
  PlateContact contact;
  Pose plate;
  double shaft_force_N = 0.0;
  double angle_deg = 0.0;
};

ToolModel tool_with_friction(double friction) {
  ToolModel model = test::shipped_tool();
  model.tool.friction = friction;
  return model;
}

/// The plate after `seconds` with the flange held still at `flange`, where it arrived sliding
/// `approach_mm` along base x in 0.5 s (so that a balanced but unstable rest, which a perfectly
/// symmetric start would keep, is left as it would be in a cell).
Rest settle(const Surface& surface, const Pose& flange, const ToolModel& model,
            double approach_mm = 0.0, double seconds = 1.0) {
  Pose start = flange;
  start.trans.x() -= approach_mm;
  auto created = ToolPhysics::create(surface, model, start);
  EXPECT_TRUE(created.ok()) << created.error();
  if (!created.ok()) return {};
  ToolPhysics& p = *created.value();
  const int approach_steps = static_cast<int>(std::lround(0.5 / p.timestep_s()));
  for (int i = 1; i <= approach_steps; ++i) {
    Pose on_the_way = flange;
    on_the_way.trans.x() -= approach_mm * (1.0 - static_cast<double>(i) / approach_steps);
    p.step(on_the_way);
  }
  const int steps = static_cast<int>(std::lround(seconds / p.timestep_s()));
  for (int i = 0; i < steps; ++i) p.step(flange);
  const Pose plate = p.plate_pose();
  return {p.joints(), p.contact(), plate, p.shaft_force_N(),
          plate_angle_deg(surface, plate, model)};
}

/// One line per case for `ctest -R PlateStatics -V`: what was measured against what was expected.
void report(const std::string& where, const char* what, double measured, double expected) {
  std::printf("  %-58s %-14s %9.4f (closed form %.4f)\n", where.c_str(), what, measured, expected);
}

// --- surfaces ------------------------------------------------------------------------------

/// A circular cylinder along y through a profile of `pitch_mm` facets: convex (a crest at
/// x = 0, z = 0) or concave (a trough there), over x in [-span, span].
Surface cylinder(double radius_mm, bool convex, double span_mm, double pitch_mm = 0.1) {
  ProfileSpec p;
  p.width_mm = 120.0;
  const int n = static_cast<int>(std::ceil(2.0 * span_mm / pitch_mm));
  for (int i = 0; i <= n; ++i) {
    const double x = -span_mm + 2.0 * span_mm * i / n;
    const double sag = radius_mm - std::sqrt(radius_mm * radius_mm - x * x);
    p.points_mm.push_back({x, convex ? -sag : sag});
  }
  SurfaceSpec s;
  s.shape = p;
  s.start_mm = std::array<double, 2>{0.0, 60.0};
  return Surface(s);
}

Surface sine(double amplitude_mm, double wavelength_mm) {
  SineSpec w;
  w.length_mm = 2.0 * wavelength_mm;
  w.width_mm = 120.0;
  w.amplitude_mm = amplitude_mm;
  w.wavelength_mm = wavelength_mm;
  SurfaceSpec s;
  s.shape = w;
  return Surface(s);
}

// --- closed forms --------------------------------------------------------------------------

/// The contact normal force of the plate resting on level ground under a vertical tool: the
/// pneumatic force plus the weight of everything the shaft carries (shaft, gimbal, plate).
double resting_force_N(const ToolModel& m) {
  constexpr double gimbal_mass_kg = 0.005;  // the gimbal body of the tool model
  return m.tool.force_N + (m.tool.moving_mass_kg + gimbal_mass_kg + m.tool.plate_mass_kg) * g_m_s2;
}

/// The tool on a convex curve with its axis along the surface normal at C: the plate tangent at
/// C is in equilibrium with the joints square (no spring torque, the contact force through the
/// pivot) and its face centre on C, so the closed-form plate angle is 0 for any tilt. Any
/// other rest is the model's error, within what friction can hold: mu N h of torque, a
/// shift of mu h of the contact along the face, mu h / R of angle.
double friction_bound_deg(const ToolModel& m, double radius_mm) {
  return rad_to_deg(m.tool.friction * m.tool.plate_thickness_mm / radius_mm);
}

/// A plate bridging a trough: face corners on the curve z(x), pivot on the tool line through
/// `line_point` along `axis` (x-z plane). Unknowns: the plate's tilt psi (its normal
/// (sin psi, -cos psi)) and the pivot's distance along the line; Newton on the two corner
/// heights. Returns the plate angle the cell reports: plate normal to the curve's normal under
/// the face centre.
template <class Height, class Slope>
double bridged_angle_deg(Height z, Slope dzdx, const Vec3& line_point, const Vec3& axis,
                         double half_length_mm, double thickness_mm, double lambda0) {
  double psi = std::atan2(axis.x(), -axis.z());  // square to the tool to begin with
  double lambda = lambda0;
  auto residual = [&](double p, double l, double out[2]) {
    const double px = line_point.x() + l * axis.x();
    const double pz = line_point.z() + l * axis.z();
    const double mx = std::sin(p), mz = -std::cos(p);  // plate normal, out of the face
    const double tx = std::cos(p), tz = std::sin(p);   // along the face
    for (int s = 0; s < 2; ++s) {
      const double sign = s == 0 ? -1.0 : 1.0;
      const double ex = px + thickness_mm * mx + sign * half_length_mm * tx;
      const double ez = pz + thickness_mm * mz + sign * half_length_mm * tz;
      out[s] = ez - z(ex);
    }
  };
  for (int it = 0; it < 50; ++it) {
    double r[2], rp[2], rl[2];
    constexpr double h = 1e-7;
    residual(psi, lambda, r);
    residual(psi + h, lambda, rp);
    residual(psi, lambda + h, rl);
    const double a = (rp[0] - r[0]) / h, b = (rl[0] - r[0]) / h;
    const double c = (rp[1] - r[1]) / h, d = (rl[1] - r[1]) / h;
    const double det = a * d - b * c;
    psi -= (d * r[0] - b * r[1]) / det;
    lambda -= (-c * r[0] + a * r[1]) / det;
  }
  const double px = line_point.x() + lambda * axis.x();
  const double fx = px + thickness_mm * std::sin(psi);
  // Out of the face, the plate's normal is (-sin psi, cos psi): -psi from straight up, towards
  // +x; the curve's normal (-z', 1) is atan(-z') from it.
  return rad_to_deg(std::abs(-psi - std::atan(-dzdx(fx))));
}

// --- convex ------------------------------------------------------------------------------------

struct CurveCase {
  std::string name;
  Surface surface;
  double radius_mm;       // of curvature at the point the tool aims at
  double contact_x;       // the crest (y = 60)
  double convex_half_mm;  // the curve is convex within this of the crest
  double facet_mm;        // the profile's facets (0: an exact curve)
};

/// What a polyline of `facet_mm` facets adds: the plate may rest flat on a facet, up to half a
/// facet's turn (facet / R) from the circle's normal under its face centre.
double facet_bound_deg(const CurveCase& c) { return rad_to_deg(0.5 * c.facet_mm / c.radius_mm); }

/// The point of the convex part of `c` whose normal is turned by `tilt_deg` about base y like
/// tool_orient's axis: z'(x) = -tan(tilt) (bisection: z' falls with x on a crest).
Vec3 point_with_normal(const CurveCase& c, double tilt_deg) {
  const double slope = -std::tan(deg_to_rad(tilt_deg));
  double lo = c.contact_x - 0.9 * c.convex_half_mm;
  double hi = c.contact_x + 0.9 * c.convex_half_mm;
  auto zp = [&](double x) {
    return (c.surface.height_mm(x + 1e-4, 60) - c.surface.height_mm(x - 1e-4, 60)) / 2e-4;
  };
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (zp(mid) > slope ? lo : hi) = mid;
  }
  const double x = 0.5 * (lo + hi);
  return {x, 60.0, c.surface.height_mm(x, 60.0)};
}

std::vector<CurveCase> convex_cases() {
  std::vector<CurveCase> cases;
  for (const double r : {40.0, 100.0, 400.0, 2000.0}) {
    // Wide enough for a normal 7 deg off the crest and the plate beside it.
    const double span = std::min(0.95 * r, r * std::sin(deg_to_rad(7.0)) + 40.0);
    cases.push_back({"cylinder R=" + std::to_string(static_cast<int>(r)), cylinder(r, true, span),
                     r, 0.0, span, 0.1});
  }
  // Sines at their crests: R = wavelength^2 / (4 pi^2 amplitude).
  for (const auto& [a, l] :
       std::vector<std::pair<double, double>>{{10, 250}, {5, 125}, {10, 500}}) {
    const double r = l * l / (4.0 * std::numbers::pi * std::numbers::pi * a);
    cases.push_back({"sine A=" + std::to_string(static_cast<int>(a)) +
                         " wavelength=" + std::to_string(static_cast<int>(l)),
                     sine(a, l), r, 0.5 * l, 0.25 * l, 0.0});
  }
  return cases;
}

TEST(PlateStatics, OnConvexCylindersAndCrestsThePlateIsTangentUnderItsFaceCentre) {
  const ToolModel model = test::shipped_tool();
  const double h = model.tool.plate_thickness_mm;
  for (const CurveCase& c : convex_cases()) {
    for (const double tilt : {-5.0, -2.5, 0.0, 2.5, 5.0}) {
      for (const double lean : {0.0, 5.0}) {
        // Aim the tool along the normal of a point of the curve whose normal is turned by `tilt`
        // (in x-z), leaning `lean` along the cylinder's axis (y) where the surface is straight:
        // the plate is tangent there with its face centre on the point.
        const Vec3 point = point_with_normal(c, tilt);
        const Orient o = tool_orient(tilt, lean);
        // The tool axis through the point along the surface normal tilted by lean about x.
        const Vec3 axis = tool_axis(o);
        const Vec3 pivot = point - h * axis;
        const Rest r = settle(c.surface, flange_for_pivot(pivot, o, model), model, 10.0);
        const std::string where = c.name + ", tool at " + std::to_string(tilt) + " deg, leaning " +
                                  std::to_string(lean) + " deg";
        ASSERT_TRUE(r.contact.touching) << where;
        report(where, "plate deg", r.angle_deg, 0.0);
        EXPECT_LE(r.angle_deg, 0.0 + 0.6) << where;
        EXPECT_LE(r.angle_deg, friction_bound_deg(model, c.radius_mm) + facet_bound_deg(c) + 0.05)
            << where;
      }
    }
  }
}

TEST(PlateStatics, WithLittleFrictionTheConvexRestIsTheClosedFormOne) {
  // Friction can hold the plate anywhere within mu h / R; with little of it only the rest of the
  // closed form is an equilibrium, to the contact's softness and the facets (0.1 mm). (Not
  // none: MuJoCo's pyramidal friction cones are ill-conditioned below mu = 0.001.)
  const ToolModel model = tool_with_friction(0.01);
  const double h = model.tool.plate_thickness_mm;
  for (const CurveCase& c : convex_cases()) {
    for (const double tilt : {-5.0, 0.0, 5.0}) {
      const Vec3 point = point_with_normal(c, tilt);
      const Orient o = tool_orient(tilt);
      const Vec3 pivot = point - h * tool_axis(o);
      const Rest r = settle(c.surface, flange_for_pivot(pivot, o, model), model, 10.0);
      const double bound = friction_bound_deg(model, c.radius_mm) + facet_bound_deg(c) + 0.05;
      report(c.name + ", mu 0.01, tool at " + std::to_string(tilt), "plate deg", r.angle_deg, 0.0);
      EXPECT_LE(r.angle_deg, bound) << c.name << ", tool at " << tilt << " deg";
      EXPECT_NEAR(r.joints.theta_y_deg, 0.0, bound) << c.name << ", tool at " << tilt << " deg";
    }
  }
}

// --- concave -----------------------------------------------------------------------------------

TEST(PlateStatics, AcrossTroughsThePlateBridgesOnItsEdges) {
  const ToolModel model = test::shipped_tool();
  const double h = model.tool.plate_thickness_mm;
  const double a = 0.5 * model.tool.plate_length_mm;
  struct Trough {
    std::string name;
    Surface surface;
    double bottom_x;
  };
  std::vector<Trough> troughs;
  for (const double r : {40.0, 100.0, 400.0, 2000.0}) {
    troughs.push_back({"cylinder R=" + std::to_string(static_cast<int>(r)),
                       cylinder(r, false, std::min(0.98 * r, 120.0)), 0.0});
  }
  troughs.push_back({"sine A=10 wavelength=250", sine(10, 250), 250.0});
  troughs.push_back({"sine A=5 wavelength=125", sine(5, 125), 125.0});
  for (const Trough& t : troughs) {
    for (const double tilt : {-5.0, 0.0, 5.0}) {
      // The tool line through the trough's bottom, tilted; the plate bridges where its two
      // edges meet the curve with the pivot on that line (Newton, above).
      const Orient o = tool_orient(tilt);
      const Vec3 axis = tool_axis(o);
      const Vec3 bottom(t.bottom_x, 60.0, t.surface.height_mm(t.bottom_x, 60.0));
      auto z = [&](double x) { return t.surface.height_mm(x, 60.0); };
      auto zp = [&](double x) { return (z(x + 1e-4) - z(x - 1e-4)) / 2e-4; };
      const double sag = 0.5 * (z(t.bottom_x - a) + z(t.bottom_x + a)) - z(t.bottom_x);
      const double expected =
          bridged_angle_deg(z, zp, bottom - 30.0 * axis, axis, a, h, 30.0 - h - sag);
      // The flange with the pivot 2 mm above the bridged rest: the shaft extends onto it.
      const Vec3 pivot = bottom - (h + sag + 2.0) * axis;
      const Rest r = settle(t.surface, flange_for_pivot(pivot, o, model), model);
      const std::string where = t.name + ", tool at " + std::to_string(tilt) + " deg";
      ASSERT_TRUE(r.contact.touching) << where;
      report(where, "plate deg", r.angle_deg, expected);
      EXPECT_GE(r.contact.points, 2) << where;
      EXPECT_LE(r.angle_deg, expected + 0.6) << where << " (closed form " << expected << ")";
      EXPECT_NEAR(r.angle_deg, expected, 0.1) << where;
    }
  }
}

// --- flat ground -------------------------------------------------------------------------------

TEST(PlateStatics, OnFlatGroundTheForceIsSteadyAndThePlateFlatEverywhereOnTheGrid) {
  const ToolModel model = test::shipped_tool();
  // Two flat grids: 10 mm cells, and one 400 mm cell as the static-step scenarios have it; each
  // cell MuJoCo's two triangles, split along its diagonal.
  auto flat_grid = [](double cell_mm) {
    GridSpec grid;
    grid.dx_mm = grid.dy_mm = cell_mm;
    const auto nodes = static_cast<std::size_t>(std::lround(400.0 / cell_mm)) + 1;
    grid.z_mm.assign(nodes, std::vector<double>(nodes, 0.0));
    SurfaceSpec spec;
    spec.shape = grid;
    return Surface(spec);
  };
  // Twenty start points: on the cells' diagonals (x = y, and x - y a multiple of 10 mm), on the
  // grid lines, on its nodes, and between.
  std::vector<std::array<double, 2>> points;
  for (int k = 0; k < 8; ++k) points.push_back({107.0 + 23.0 * k, 107.0 + 23.0 * k});
  points.push_back({157.0, 157.0});
  points.push_back({163.0, 153.0});
  for (int k = 0; k < 4; ++k) points.push_back({100.0 + 40.0 * k, 200.0});
  for (int k = 0; k < 3; ++k) points.push_back({125.0 + 30.0 * k, 170.0});
  for (int k = 0; k < 3; ++k) points.push_back({133.3 + 41.7 * k, 221.9 - 17.3 * k});
  ASSERT_EQ(points.size(), 20u);
  const double expected_N = resting_force_N(model);
  for (const double cell_mm : {10.0, 400.0}) {
    const Surface ground = flat_grid(cell_mm);
    for (const auto& [x, y] : points) {
      const Orient o = tool_orient(0.0);
      const Vec3 pivot(x, y, model.tool.plate_thickness_mm);
      const Pose flange = flange_for_pivot(pivot, o, model);
      auto created = ToolPhysics::create(ground, model, flange);
      ASSERT_TRUE(created.ok()) << created.error();
      ToolPhysics& p = *created.value();
      for (int i = 0; i < 1000; ++i) p.step(flange);
      // One paper cycle (150 ms) after settling.
      double lo = 1e9, hi = -1e9, sum = 0.0, angle = 0.0;
      const int n = 150;
      for (int i = 0; i < n; ++i) {
        p.step(flange);
        const double f = p.contact().normal_force_N;
        lo = std::min(lo, f);
        hi = std::max(hi, f);
        sum += f;
        angle = std::max(angle, plate_angle_deg(ground, p.plate_pose(), model));
      }
      const double mean = sum / n;
      const std::string where = "at (" + std::to_string(x) + ", " + std::to_string(y) + ") of " +
                                std::to_string(cell_mm) + " mm cells";
      report(where, "force N", mean, expected_N);
      report(where, "force +- %", 100.0 * std::max(hi - mean, mean - lo) / mean, 0.0);
      EXPECT_NEAR(mean, expected_N, 0.02 * expected_N) << where;
      EXPECT_LE(hi, 1.05 * mean) << where;
      EXPECT_GE(lo, 0.95 * mean) << where;
      EXPECT_LT(angle, 0.1) << where;
    }
  }
}

// --- the shaft -----------------------------------------------------------------------------

TEST(PlateStatics, TurningTheToolAboutThePivotLeavesThePlateFlatAndPressed) {
  // The static step of theta_x as the robot executes it: the tool turns about the plate pivot
  // (the TCP), here at 5 to 40 deg/s, on flat ground; the plate stays on the ground, flat, with
  // the pneumatic force steady, the joint taking the turn. The turn starts and stops as a robot
  // does, behind its servo's lag (the fast preset's, 12 ms first order: the shortest).
  const ToolModel model = test::shipped_tool();
  const Surface ground(test::flat_surface(300.0));
  const Vec3 pivot(157.0, 157.0, model.tool.plate_thickness_mm);
  for (const double rate_deg_s : {5.0, 20.0, 40.0}) {
    auto flange_at = [&](double turn_deg) {
      return flange_for_pivot(pivot, tool_orient(0.0, turn_deg), model);
    };
    auto created = ToolPhysics::create(ground, model, flange_at(0.0));
    ASSERT_TRUE(created.ok()) << created.error();
    ToolPhysics& p = *created.value();
    for (int i = 0; i < 500; ++i) p.step(flange_at(0.0));
    const double dt = p.timestep_s();
    const int steps = static_cast<int>(std::lround(6.0 / rate_deg_s / dt));
    double angle = 0.0, lo = 1e9, hi = -1e9, dz_lo = 1e9, dz_hi = -1e9;
    constexpr double servo_lag_s = 0.012;
    const double follow = 1.0 - std::exp(-dt / servo_lag_s);
    double turn = 0.0;
    for (int i = 1; i <= steps + 300; ++i) {
      turn += follow * (rate_deg_s * dt * std::min(i, steps) - turn);
      p.step(flange_at(turn));
      angle = std::max(angle, plate_angle_deg(ground, p.plate_pose(), model));
      lo = std::min(lo, p.contact().normal_force_N);
      hi = std::max(hi, p.contact().normal_force_N);
      dz_lo = std::min(dz_lo, p.joints().dz_mm);
      dz_hi = std::max(dz_hi, p.joints().dz_mm);
    }
    const std::string where = "turning at " + std::to_string(rate_deg_s) + " deg/s";
    const double expected_N = resting_force_N(model);
    report(where, "plate deg", angle, 0.0);
    report(where, "force lo N", lo, expected_N);
    report(where, "force hi N", hi, expected_N);
    report(where, "dz spread mm", dz_hi - dz_lo, 0.0);
    EXPECT_LT(angle, 0.1) << where;
    EXPECT_GE(lo, 0.95 * expected_N) << where;
    EXPECT_LE(hi, 1.05 * expected_N) << where;
    EXPECT_LT(dz_hi - dz_lo, 0.05) << where;
    EXPECT_NEAR(std::abs(p.joints().theta_x_deg), 6.0, 0.1) << where;
  }
}

TEST(PlateStatics, ShaftForceAndExtensionAtRestAreThePneumaticModels) {
  const ToolModel model = test::shipped_tool();
  const Surface ground(test::flat_surface(400.0));
  const double h = model.tool.plate_thickness_mm;
  for (const double extension : {-6.0, -2.0, 0.0, 3.0, 6.0}) {
    for (const double tilt : {0.0, 5.0}) {
      // The flange where the face reaches the ground with the shaft out by `extension` along a
      // tool tilted by `tilt` (the plate turns back to lie flat): height (L_mid + dz) cos(tilt) +
      // h.
      const Orient o = tool_orient(tilt);
      Pose flange;
      flange.rot = o;
      flange.trans =
          Vec3(200.0, 200.0, (model.tool.l_mid_mm + extension) * std::cos(deg_to_rad(tilt)) + h);
      const Rest r = settle(ground, flange, model);
      const std::string where =
          "dz " + std::to_string(extension) + " mm, tool at " + std::to_string(tilt) + " deg";
      // Soft contact: the plate sinks about 0.01 mm into the ground at 23 N.
      report(where, "dz mm", r.joints.dz_mm, extension);
      report(where, "shaft N", r.shaft_force_N, model.tool.force_N);
      EXPECT_NEAR(r.joints.dz_mm, extension, 0.05) << where;
      // The plate turns back by the tool's tilt to lie flat (rapid/PROTOCOL.md's signs: a tool
      // turned about base y by +tilt sees the ground turned by +tilt about its own y).
      EXPECT_NEAR(r.joints.theta_y_deg, tilt, 0.1) << where;
      // At rest the cylinder's damping is silent and the end stops are not reached: the flange
      // feels the pneumatic force alone.
      EXPECT_NEAR(r.shaft_force_N, model.tool.force_N, 0.05) << where;
      if (tilt == 0.0) {
        EXPECT_NEAR(r.contact.normal_force_N, resting_force_N(model), 0.1) << where;
      }
    }
  }
}

// --- moving --------------------------------------------------------------------------------

TEST(PlateStatics, TheCrestAngleDoesNotDependOnSpeedBeyondFriction) {
  const ToolModel model = test::shipped_tool();
  const double amplitude = 5.0, wavelength = 250.0;
  const Surface wave = sine(amplitude, wavelength);
  const double radius =
      wavelength * wavelength / (4.0 * std::numbers::pi * std::numbers::pi * amplitude);
  const double crest_x = 0.5 * wavelength;
  std::vector<double> angles;
  for (const double speed : {5.0, 50.0, 150.0}) {
    const Orient o = tool_orient(0.0);
    // Pivot at the wave's mean height plus the plate: the shaft takes +-5 mm.
    const double start_x = crest_x - 40.0;
    Pose flange = flange_for_pivot(Vec3(start_x, 60.0, model.tool.plate_thickness_mm), o, model);
    auto created = ToolPhysics::create(wave, model, flange);
    ASSERT_TRUE(created.ok()) << created.error();
    ToolPhysics& p = *created.value();
    for (int i = 0; i < 500; ++i) p.step(flange);
    double previous_x = -1.0, at_crest = -1.0;
    const double dt = p.timestep_s();
    while (at_crest < 0.0) {
      flange.trans.x() += speed * dt;
      p.step(flange);
      const Pose plate = p.plate_pose();
      const Vec3 face = pose_vect(plate, Vec3(0.0, 0.0, model.tool.plate_thickness_mm));
      if (previous_x >= 0.0 && previous_x < crest_x && face.x() >= crest_x) {
        at_crest = plate_angle_deg(wave, plate, model);
      }
      previous_x = face.x();
      ASSERT_LT(flange.trans.x(), crest_x + 20.0) << "the face never crossed the crest";
    }
    EXPECT_TRUE(p.contact().touching) << speed << " mm/s";
    angles.push_back(at_crest);
  }
  const double bound = friction_bound_deg(model, radius);
  for (std::size_t i = 0; i < angles.size(); ++i) {
    report("crest at " + std::to_string(std::array{5, 50, 150}[i]) + " mm/s", "plate deg",
           angles[i], 0.0);
  }
  const auto [lo, hi] = std::minmax_element(angles.begin(), angles.end());
  EXPECT_LE(*hi - *lo, bound) << "crest angles " << angles[0] << ", " << angles[1] << ", "
                              << angles[2] << " deg at 5, 50, 150 mm/s";
  for (const double a : angles) EXPECT_LE(a, bound + 0.05);
}

}  // namespace
}  // namespace contourd::cell::contact_statics
