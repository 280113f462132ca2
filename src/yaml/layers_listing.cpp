// The merged document of layers as block YAML, with where each value came from.
#include <string>

#include "contourd/yaml/layers.hpp"

namespace contourd::yaml {
namespace {

std::string flow(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

std::string where(const YAML::Node& value, const Origin& origin) {
  if (!origin.has_positions || value.Mark().is_null()) return origin.file;
  return origin.file + ":" + std::to_string(value.Mark().line + 1);
}

void list(const YAML::Node& map, const std::string& path, int depth, const Diagnostics& diag,
          std::string& out) {
  const std::string indent(2 * static_cast<std::size_t>(depth), ' ');
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.Scalar();
    const std::string key_path = path.empty() ? key : path + "." + key;
    if (it->second.IsMap() && it->second.size() > 0) {
      out += indent + key + ":\n";
      list(it->second, key_path, depth + 1, diag, out);
      continue;
    }
    std::string line = indent + key + ": " + flow(it->second);
    if (line.size() < 48) line.resize(48, ' ');
    out += line + "  # " + where(it->second, diag.origin_of(key_path)) + "\n";
  }
}

}  // namespace

std::string listing_with_origins(const YAML::Node& document, const Diagnostics& diag) {
  std::string out;
  list(document, "", 0, diag, out);
  return out;
}

}  // namespace contourd::yaml
