// Entry points of the configuration loader: reading the file, parsing YAML, and turning the
// collected errors into a failed LoadResult. The key-by-key work is in sections.cpp.
#include "contourd/config/loader.hpp"

#include <exception>
#include <utility>

#include "contourd/yaml/document.hpp"
#include "contourd/yaml/map_reader.hpp"
#include "sections.hpp"

namespace contourd::config {
namespace {

constexpr std::string_view contents = "sections (cycle, control, motion, ...)";

util::Failure<ConfigErrors> failed(yaml::Diagnostics& diag) {
  return util::fail(ConfigErrors{diag.take_sorted()});
}

LoadResult read(const std::optional<YAML::Node>& root, const std::string& name,
                yaml::Diagnostics& diag) {
  if (!root) return failed(diag);
  Config config;
  config.source_path = name;
  yaml::MapReader top = yaml::MapReader::root(*root, diag);
  detail::read_config(top, config);
  if (!diag.empty()) return failed(diag);
  return config;
}

LoadResult parse_and_read(std::string_view text, const std::string& name) {
  yaml::Diagnostics diag(name);
  return read(yaml::parse_map_document(std::string(text), diag, contents), name, diag);
}

util::Failure<ConfigErrors> internal_failure(const std::string& name, const char* what) {
  return util::fail(ConfigErrors{
      {ConfigError{name, 0, 0, "", std::string("internal error while reading: ") + what}}});
}

}  // namespace

std::string ConfigErrors::str() const { return yaml::format_errors(all); }

LoadResult load_string(std::string_view yaml, const std::string& name) {
  try {
    return parse_and_read(yaml, name);
  } catch (const std::exception& e) {
    return internal_failure(name, e.what());
  } catch (...) {
    return internal_failure(name, "unknown exception");
  }
}

LoadResult load_file(const std::string& path) {
  try {
    yaml::Diagnostics diag(path);
    if (const auto text = yaml::read_file(path, diag)) return load_string(*text, path);
    return failed(diag);
  } catch (const std::exception& e) {
    return internal_failure(path, e.what());
  } catch (...) {
    return internal_failure(path, "unknown exception");
  }
}

LoadResult load(const yaml::Layers& layers) {
  if (layers.above.empty()) return load_file(layers.base);
  try {
    yaml::Diagnostics diag(layers.base);
    return read(yaml::load_layers(layers, diag, contents), layers.describe(), diag);
  } catch (const std::exception& e) {
    return internal_failure(layers.describe(), e.what());
  } catch (...) {
    return internal_failure(layers.describe(), "unknown exception");
  }
}

Listing list(const yaml::Layers& layers) {
  try {
    yaml::Diagnostics diag(layers.base);
    const auto root = yaml::load_layers(layers, diag, contents);
    if (!root || !diag.empty()) return failed(diag);
    return yaml::listing_with_origins(*root, diag);
  } catch (const std::exception& e) {
    return internal_failure(layers.describe(), e.what());
  } catch (...) {
    return internal_failure(layers.describe(), "unknown exception");
  }
}

}  // namespace contourd::config
