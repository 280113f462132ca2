#pragma once
// The world routines a RAPID module may call in the virtual cell, with their signatures from
// ABB's manuals (RAPID Instructions, Functions and Data types, RobotWare 6; Application manual
// Controller software IRC5, socket messaging): written once, here. rapid_sockets.cpp,
// rapid_motion.cpp and rapid_io.cpp register their implementations under these; the engine's own
// tests register fakes under the same. Parameters of types the engine does not model (MoveL's
// \ID identno and \Inpos stoppointdata, CRobT's \TaskRef taskid) are left out, so the checker
// rejects them.
#include <string_view>
#include <vector>

#include "contourd/cell/rapid/engine.hpp"

namespace contourd::cell {

const std::vector<rapid::RoutineSpec>& world_routine_specs();
/// The spec of world routine `name` (it must be one of them).
const rapid::RoutineSpec& world_spec(std::string_view name);

}  // namespace contourd::cell
