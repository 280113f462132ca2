#pragma once
// The world routines a module calls in the virtual cell, under the signatures the cell declares
// (src/cell/rapid_world_specs.cpp, from ABB's manuals), registered as stubs or as a test's own
// functions: the engine's tests run programs against this fake world.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "contourd/cell/rapid/engine.hpp"
#include "rapid_world_specs.hpp"

namespace contourd::rapid_world {

using cell::rapid::Arguments;
using cell::rapid::CallContext;
using cell::rapid::Engine;
using cell::rapid::ParamSpec;
using cell::rapid::RoutineSpec;
using cell::rapid::Value;
using Mode = ParamSpec::Mode;

/// The instructions and functions, as the cell declares them (src/cell/rapid_world_specs.cpp).
inline const std::vector<RoutineSpec>& world_specs() { return cell::world_routine_specs(); }

using WorldFunction = std::function<Value(Arguments&, CallContext&)>;

/// Registers every world routine: `impl[name]` where given, else a stub that does nothing (and
/// for CRobT returns the default robtarget).
inline void add_world(Engine& engine, const std::map<std::string, WorldFunction>& impl = {}) {
  for (RoutineSpec spec : world_specs()) {  // a copy: the engine takes it
    const auto it = impl.find(spec.name);
    if (spec.returns) {
      const std::string type = *spec.returns;
      WorldFunction fn =
          it != impl.end() ? it->second : WorldFunction([&engine, type](Arguments&, CallContext&) {
            return *engine.default_value(type);
          });
      engine.add_function(std::move(spec), std::move(fn));
    } else {
      WorldFunction fn = it != impl.end() ? it->second : WorldFunction{};
      engine.add_instruction(std::move(spec), [fn](Arguments& a, CallContext& c) {
        if (fn) fn(a, c);
      });
    }
  }
}

}  // namespace contourd::rapid_world
