#pragma once
// Loading and validating config/contourd.yaml, alone or with overlays and KEY=VALUE settings on
// top of it (yaml/layers.hpp). Everything is checked before anything is used: a LoadResult is
// a complete Config or every error found (never a partial Config), a util::Result like every
// other fallible start-up path.
#include <string>
#include <string_view>
#include <vector>

#include "contourd/config/config.hpp"
#include "contourd/util/result.hpp"
#include "contourd/yaml/error.hpp"
#include "contourd/yaml/layers.hpp"

namespace contourd::config {

/// One problem: file, line, column, key path ("control.theta_x.P") and message; str() gives
/// "file:line:column: key_path: message". The same type as every YAML reader's error.
using ConfigError = yaml::Error;
/// Where a configuration comes from: the base file and the overlays and settings above it.
using Sources = yaml::Layers;
using Source = yaml::Layer;

/// Every problem found, sorted by file, line and column (never empty in a failed result).
struct ConfigErrors {
  std::vector<ConfigError> all;
  /// All errors, one "file:line:column: key_path: message" per line.
  std::string str() const;
};
using LoadResult = util::Result<Config, ConfigErrors>;

LoadResult load_file(const std::string& path);
/// The base file with the layers above it, merged, then validated as one configuration; each
/// error names the file (or setting) its key came from.
LoadResult load(const yaml::Layers& layers);
/// The merged document of `layers` as YAML with each value's origin (contourd --print-config),
/// or the errors of reading and merging them (the keys themselves are not validated here).
using Listing = util::Result<std::string, ConfigErrors>;
Listing list(const yaml::Layers& layers);
/// `name` stands for the file name in messages.
LoadResult load_string(std::string_view yaml, const std::string& name);

}  // namespace contourd::config
