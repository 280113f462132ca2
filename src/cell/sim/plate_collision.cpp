#include "plate_collision.hpp"

#include <array>
#include <mutex>

#include "contourd/cell/sim/plate_contact.hpp"

namespace contourd::cell {
namespace {

constexpr double mm_per_m = 1000.0;

struct Registration {
  const mjModel* model = nullptr;
  const Surface* surface = nullptr;
};

// One lock per collision call: the cell's physics is not the daemon's cycle, and a test may
// build its models on several threads.
std::mutex registry_mutex;
std::array<Registration, 32> registry;
mjfCollision mujoco_hfield_box = nullptr;

const Surface* registered_surface(const mjModel* m) {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  for (const Registration& r : registry) {
    if (r.model == m) return r.surface;
  }
  return nullptr;
}

/// mjfCollision for (height field, box): geom1 is the height field (MuJoCo orders the pair by
/// type), the contact normal points from it to the box, dist < 0 is penetration.
int plate_on_surface(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2,
                     mjtNum margin) {
  const Surface* surface = registered_surface(m);
  if (surface == nullptr) return mujoco_hfield_box(m, d, con, g1, g2, margin);
  const mjtNum* pos = d->geom_xpos + 3 * g2;
  const mjtNum* mat = d->geom_xmat + 9 * g2;  // row major: column j is the box's axis j
  const mjtNum* size = m->geom_size + 3 * g2;
  PlateFace face;
  face.axis_u = Vec3(mat[0], mat[3], mat[6]);
  face.axis_v = Vec3(mat[1], mat[4], mat[7]);
  const Vec3 axis_w(mat[2], mat[5], mat[8]);  // out of the face: tool z, towards the surface
  face.centre_mm = (Vec3(pos[0], pos[1], pos[2]) + size[2] * axis_w) * mm_per_m;
  face.half_u_mm = size[0] * mm_per_m;
  face.half_v_mm = size[1] * mm_per_m;
  const FaceContacts found = face_contacts(face, *surface, margin * mm_per_m);
  for (int i = 0; i < found.count; ++i) {
    const FaceContact& c = found.points[i];
    mjContact& out = con[i];
    out.dist = c.distance_mm / mm_per_m;
    // Half way between the face and the surface, as MuJoCo's own functions place a contact.
    const Vec3 at = (c.face_point_mm - 0.5 * c.distance_mm * c.normal) / mm_per_m;
    for (int k = 0; k < 3; ++k) {
      out.pos[k] = at[k];
      out.frame[k] = c.normal[k];
    }
    for (int k = 3; k < 9; ++k) out.frame[k] = 0.0;  // MuJoCo completes the tangents
  }
  return found.count;
}

void install_once() {
  static const bool installed = [] {
    mujoco_hfield_box = mjCOLLISIONFUNC[mjGEOM_HFIELD][mjGEOM_BOX];
    mjCOLLISIONFUNC[mjGEOM_HFIELD][mjGEOM_BOX] = plate_on_surface;
    return true;
  }();
  (void)installed;
}

}  // namespace

bool register_plate_surface(const mjModel* model, const Surface* surface) {
  install_once();
  const std::lock_guard<std::mutex> lock(registry_mutex);
  for (Registration& r : registry) {
    if (r.model == nullptr) {
      r = {model, surface};
      return true;
    }
  }
  return false;
}

void unregister_plate_surface(const mjModel* model) {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  for (Registration& r : registry) {
    if (r.model == model) r = {};
  }
}

}  // namespace contourd::cell
