#pragma once
// Where the tool's flat rigid plate touches the surface: the contact points MuJoCo's solver gets
// for the plate (tool_physics.cpp puts face_contacts in MuJoCo's collision table for the
// plate-surface pair). The face is the plate's real face, a 40 x 40 mm rectangle, and the surface
// the scenario's exact heights (Surface), not a sampled height field or a set of spheres:
//
//   - the face's corners, and the corners of the part of it that is over the object (the
//     object's own edges);
//   - along each edge of that polygon, the points where the gap to the surface has a minimum
//     (a crest, a ridge or a kink the edge crosses);
//   - inside it, the points where the gap has a strict minimum (a crest or a peak under the
//     face).
//
// A flat face on flat ground gets its four corners (as MuJoCo's box on a plane); on a convex
// crest the one point where the face is tangent, which moves on as the plate rolls, so the plate
// rocks on the crest's curvature (stiffness N (R + h)) instead of falling from one row of points
// onto two; across a trough the edges bridge it. The closed-form statics these give are in
// src/cell/README.md ("Tool and surface"). No allocation: fixed arrays.
#include <array>

#include "contourd/cell/geometry/geometry.hpp"
#include "contourd/cell/sim/surface.hpp"

namespace contourd::cell {

/// The plate's contact face, base frame, mm.
struct PlateFace {
  Vec3 centre_mm = Vec3::Zero();
  Vec3 axis_u = Vec3::UnitX();  ///< unit, along the face's length (tool x)
  Vec3 axis_v = Vec3::UnitY();  ///< unit, along its width (tool y)
  double half_u_mm = 20.0;
  double half_v_mm = 20.0;
};

/// One contact point.
struct FaceContact {
  Vec3 face_point_mm = Vec3::Zero();  ///< the point of the face
  Vec3 normal = Vec3::UnitZ();        ///< the surface's unit normal there, out of the surface
  double distance_mm = 0.0;           ///< face to surface along the normal; < 0: into it
};

constexpr int max_face_contacts = 16;

struct FaceContacts {
  std::array<FaceContact, max_face_contacts> points{};
  int count = 0;
};

/// The contacts of `face` with `surface` closer than `margin_mm` (or into it): none when the face
/// is not over the object. The distance is the vertical gap times the normal's z (exact on a
/// plane, first order on a curved surface: errors of gap x slope^2 at 0.01 mm of penetration).
FaceContacts face_contacts(const PlateFace& face, const Surface& surface, double margin_mm);

}  // namespace contourd::cell
