#pragma once
// The plate-surface pair in MuJoCo's collision table (mjCOLLISIONFUNC, public in mujoco.h: "the
// user can replace these with custom routines"): for a model registered here the height field
// and the plate's box collide through face_contacts (plate_contact.hpp) on the exact surface;
// every other height-field-box pair keeps MuJoCo's own function. The table is one per process,
// so the registry is too (a few models at a time: tests build several).
#include <mujoco/mujoco.h>

#include "contourd/cell/sim/surface.hpp"

namespace contourd::cell {

/// From now on the height field of `model` collides with its boxes as `surface` and flat faces.
/// False when the registry is full (more models at once than any run or test builds).
bool register_plate_surface(const mjModel* model, const Surface* surface);
void unregister_plate_surface(const mjModel* model);

}  // namespace contourd::cell
