#pragma once
// The routines a program can call besides its own: the engine's pure built-ins and the host's
// (the cell's world routines). One calling convention for both: a RoutineSpec the checker holds
// every call to, and a function of (Arguments, CallContext). A host routine hides a built-in of
// the same name.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "ast.hpp"
#include "contourd/cell/rapid/engine.hpp"
#include "types.hpp"

namespace contourd::cell::rapid {

struct RoutineDef {
  RoutineSpec spec;
  HostFunction fn;  ///< an instruction's result is ignored
  bool host = false;
  /// Alternative groups of which one argument must be given (EulerZYX's \X | \Y | \Z).
  std::vector<int> required_groups;

  // Resolved from the spec's type names; type == nullptr is anytype.
  std::vector<StaticType> param_types;
  StaticType return_type;

  bool is_function() const { return spec.returns.has_value(); }
  /// The parameter `name` (case-insensitive), or -1.
  int param(std::string_view name) const;
};

class RoutineTable {
 public:
  /// Throws std::invalid_argument for an unknown type name or a malformed spec.
  void add(RoutineDef def, const TypeTable& types);
  /// A host routine if there is one by that name, else a built-in; nullptr if neither.
  const RoutineDef* find(std::string_view name) const;

 private:
  std::map<std::string, RoutineDef> builtins_;
  std::map<std::string, RoutineDef> host_;
};

/// Resolves "num", "robtarget{*}" or "anytype" (type == nullptr) against the type table; throws
/// std::invalid_argument naming `context` for an unknown type.
StaticType resolve_type_name(const std::string& name, const TypeTable& types,
                             const std::string& context);

}  // namespace contourd::cell::rapid
