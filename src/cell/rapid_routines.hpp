#pragma once
// What every file of the program's world routines (rapid_sockets.cpp, rapid_motion.cpp,
// rapid_io.cpp, rapid_egm.cpp) needs and nothing else includes: the world they act on, the
// routines' ABB signatures, the engine's calling convention, and the registration of plain
// instructions by name.
#include <initializer_list>
#include <string_view>
#include <utility>

#include "rapid_world.hpp"
#include "rapid_world_specs.hpp"

namespace contourd::cell {

using rapid::Arguments;
using rapid::CallContext;
using rapid::ErrorCode;
using rapid::Value;

/// A world instruction: what a call of it does to the world.
using WorldInstruction = void (*)(RapidWorld&, Arguments&, CallContext&);

/// Registers each instruction under its world spec (rapid_world_specs.cpp), acting on `w`.
inline void add_world_instructions(
    rapid::Engine& engine, RapidWorld& w,
    std::initializer_list<std::pair<std::string_view, WorldInstruction>> instructions) {
  for (const auto& instruction : instructions) {
    // (Not a structured binding: clang 14 cannot capture one.)
    const WorldInstruction run = instruction.second;
    engine.add_instruction(world_spec(instruction.first),
                           [&w, run](Arguments& a, CallContext& c) { run(w, a, c); });
  }
}

}  // namespace contourd::cell
