#pragma once
// One document from layers: a base file, then overlay files and KEY=VALUE settings on top of it,
// in the order given. Maps merge key by key; any other value (a number, a string, a list) is
// replaced whole by the layer above. Every error is reported where its key came from: the
// overlay's file:line:column, or the setting's own text ("--set control.dz.P=0.2").
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "contourd/yaml/diagnostics.hpp"

namespace contourd::yaml {

struct Layer {
  enum class Kind : std::uint8_t { file, setting };
  Kind kind = Kind::file;
  /// The overlay's path, or the setting as given: "dotted.key=value", the value YAML (a number,
  /// a word, a flow list such as [[0, -8], [3300, 8]]).
  std::string text;

  static Layer file(std::string path) { return Layer{Kind::file, std::move(path)}; }
  static Layer setting(std::string key_equals_value) {
    return Layer{Kind::setting, std::move(key_equals_value)};
  }
  /// How messages name it: the path, or "--set dotted.key=value".
  std::string name() const;
};

struct Layers {
  std::string base;          ///< the base file's path
  std::vector<Layer> above;  ///< in the order they apply, the last one wins
  /// "base" alone, or "base + overlay + --set key=value" (for log lines).
  std::string describe() const;
};

/// The merged document, a map of `contents` ("sections (cycle, control, ...)"); nullopt after
/// every problem of every layer was reported to `diag` (built with layers.base as its file).
/// With no layer above the base, exactly parse_map_document of the base file. With layers, a key
/// given twice in one map of any layer is reported and nothing is merged.
std::optional<YAML::Node> load_layers(const Layers& layers, Diagnostics& diag,
                                      std::string_view contents);

/// The merged document as block YAML, one `key: value` line per value (lists in flow style),
/// each followed by a comment naming where it came from (file:line, or the setting).
std::string listing_with_origins(const YAML::Node& document, const Diagnostics& diag);

}  // namespace contourd::yaml
