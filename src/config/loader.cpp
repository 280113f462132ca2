// Entry points of the configuration loader: reading the file, parsing YAML, and turning the
// collected errors into a LoadResult. The key-by-key work is in sections.cpp.
#include "contourd/config/loader.hpp"

#include <exception>
#include <utility>

#include "contourd/yaml/document.hpp"
#include "contourd/yaml/map_reader.hpp"
#include "sections.hpp"

namespace contourd::config {
namespace {

constexpr std::string_view contents = "sections (cycle, control, motion, ...)";

LoadResult read(const std::optional<YAML::Node>& root, const std::string& name,
                yaml::Diagnostics& diag) {
  LoadResult result;
  if (root) {
    Config config;
    config.source_path = name;
    yaml::MapReader top = yaml::MapReader::root(*root, diag);
    detail::read_config(top, config);
    if (diag.empty()) result.config = std::move(config);
  }
  result.errors = diag.take_sorted();
  return result;
}

LoadResult parse_and_read(std::string_view text, const std::string& name) {
  yaml::Diagnostics diag(name);
  return read(yaml::parse_map_document(std::string(text), diag, contents), name, diag);
}

LoadResult internal_failure(const std::string& name, const char* what) {
  LoadResult result;
  result.errors.push_back(
      ConfigError{name, 0, 0, "", std::string("internal error while reading: ") + what});
  return result;
}

}  // namespace

std::string LoadResult::message() const { return yaml::format_errors(errors); }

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
    LoadResult result;
    result.errors = diag.take_sorted();
    return result;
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
  Listing listing;
  try {
    yaml::Diagnostics diag(layers.base);
    if (const auto root = yaml::load_layers(layers, diag, contents)) {
      listing.text = yaml::listing_with_origins(*root, diag);
    }
    listing.errors = diag.take_sorted();
  } catch (const std::exception& e) {
    listing.errors = internal_failure(layers.describe(), e.what()).errors;
  }
  return listing;
}

}  // namespace contourd::config
