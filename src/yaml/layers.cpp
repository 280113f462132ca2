// Merging a base document with the layers above it (overlay files, KEY=VALUE settings).
#include "contourd/yaml/layers.hpp"

#include <cctype>
#include <string>
#include <utility>

#include "contourd/yaml/document.hpp"
#include "contourd/yaml/values.hpp"

namespace contourd::yaml {
namespace {

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

/// The value of `map`'s entry `key`, or an invalid node when there is none.
YAML::Node find(YAML::Node& map, const std::string& key) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

/// Every key given twice in one map of `node`, reported in `origin`. True when there was none.
bool no_duplicates(const YAML::Node& node, const std::string& path, const Origin& origin,
                   Diagnostics& diag) {
  bool clean = true;
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      clean &= no_duplicates(node[i], path + "[" + std::to_string(i) + "]", origin, diag);
    }
  }
  if (!node.IsMap()) return clean;
  std::vector<std::pair<std::string, YAML::Mark>> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) continue;  // the reader names a key that is no plain name
    const std::string& key = it->first.Scalar();
    for (const auto& [earlier, at] : seen) {
      if (earlier == key) {
        diag.add_in(origin, it->first.Mark(), join(path, key),
                    "duplicate key; first given at line " + std::to_string(at.line + 1));
        clean = false;
      }
    }
    seen.emplace_back(key, it->first.Mark());
    clean &= no_duplicates(it->second, join(path, key), origin, diag);
  }
  return clean;
}

/// `over` merged into `base` (both maps): maps key by key, anything else replaced whole; each
/// key `over` sets now comes from `origin`.
void merge(YAML::Node base, const YAML::Node& over, const std::string& path, const Origin& origin,
           Diagnostics& diag) {
  for (auto it = over.begin(); it != over.end(); ++it) {
    if (!it->first.IsScalar()) {
      diag.add_in(origin, it->first.Mark(), join(path, "?"),
                  "a key must be a plain name, got " + describe_node(it->first));
      continue;
    }
    const std::string key_path = join(path, it->first.Scalar());
    YAML::Node current = find(base, it->first.Scalar());
    if (current.IsDefined() && current.IsMap() && it->second.IsMap()) {
      merge(current, it->second, key_path, origin, diag);
      continue;
    }
    if (current.IsDefined()) {
      base[it->first.Scalar()] = it->second;
    } else {
      base.force_insert(it->first, it->second);
    }
    diag.set_origin(key_path, origin);
  }
}

bool plain_key(std::string_view word) {
  if (word.empty()) return false;
  for (const char c : word) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_') return false;
  }
  return true;
}

/// A setting "a.b.c=value" as the map {a: {b: {c: value}}}; nullopt after reporting why not.
std::optional<YAML::Node> setting_document(const Layer& layer, const Origin& origin,
                                           Diagnostics& diag) {
  const std::size_t eq = layer.text.find('=');
  const std::string key_path = layer.text.substr(0, eq);
  std::vector<std::string> keys;
  for (std::size_t from = 0;;) {
    const std::size_t dot = key_path.find('.', from);
    keys.push_back(key_path.substr(from, dot == std::string::npos ? dot : dot - from));
    if (dot == std::string::npos) break;
    from = dot + 1;
  }
  bool keys_ok = eq != std::string::npos;
  for (const std::string& k : keys) keys_ok &= plain_key(k);
  if (!keys_ok) {
    diag.add_in(origin, YAML::Mark::null_mark(), "",
                "expected KEY=VALUE with a dotted key path of plain names (control.dz.P=0.2)");
    return std::nullopt;
  }
  Diagnostics value_diag(origin.file);
  auto value = parse_single_document(layer.text.substr(eq + 1), value_diag);
  if (!value) {
    for (const Error& e : value_diag.take_sorted()) {
      diag.add_in(origin, YAML::Mark::null_mark(), key_path, "the value is " + e.message);
    }
    return std::nullopt;
  }
  YAML::Node node = *value;
  for (auto k = keys.rbegin(); k != keys.rend(); ++k) {
    YAML::Node map(YAML::NodeType::Map);
    map[*k] = node;
    node = map;
  }
  return node;
}

}  // namespace

std::string Layer::name() const { return kind == Kind::file ? text : "--set " + text; }

std::string Layers::describe() const {
  std::string s = base;
  for (const Layer& l : above) s += " + " + l.name();
  return s;
}

std::optional<YAML::Node> load_layers(const Layers& layers, Diagnostics& diag,
                                      std::string_view contents) {
  auto document = load_map_file(layers.base, diag, contents);
  if (layers.above.empty()) return document;
  bool ok = document.has_value() && no_duplicates(*document, "", diag.origin_of(""), diag);
  std::vector<std::pair<YAML::Node, Origin>> tops;
  for (std::size_t i = 0; i < layers.above.size(); ++i) {
    const Layer& layer = layers.above[i];
    const Origin origin{layer.name(), static_cast<int>(i + 1), layer.kind == Layer::Kind::file};
    std::optional<YAML::Node> top;
    if (layer.kind == Layer::Kind::setting) {
      top = setting_document(layer, origin, diag);
    } else {
      Diagnostics layer_diag(origin.file);
      top = load_map_file(layer.text, layer_diag, contents);
      diag.add_found(origin.layer, layer_diag.take_sorted());
      if (top && !no_duplicates(*top, "", origin, diag)) top.reset();
    }
    ok &= top.has_value();
    if (top) tops.emplace_back(*top, origin);
  }
  if (!ok) return std::nullopt;
  for (const auto& [top, origin] : tops) merge(*document, top, "", origin, diag);
  return document;
}

}  // namespace contourd::yaml
