#pragma once
// Collecting the errors of one file. Reading goes on after an error, so that one pass reports
// everything that is wrong with a file; text from the file is made safe for one log line first.
#include <yaml-cpp/mark.h>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "contourd/yaml/error.hpp"

namespace contourd::yaml {

/// `s` safe for one log line: control characters and bytes that are not well-formed UTF-8
/// escaped (\n, \t, \r, \xNN).
std::string printable(std::string_view s);

/// `s` cut to at most 40 bytes ("..." included) at a character boundary, so that one long value
/// cannot flood the log.
std::string shorten(std::string_view s);

/// Where a value came from: its file (or, for a command-line setting, the setting's text, which
/// has no lines), and the place of that source among the layers (0: the base file).
struct Origin {
  std::string file;
  int layer = 0;
  bool has_positions = true;  ///< false for a setting: its marks are not lines of a file
};

class Diagnostics {
 public:
  explicit Diagnostics(std::string file) : base_{std::move(file), 0, true} {}
  /// `at` is yaml-cpp's 0-based mark; a null mark gives line/column 0 (unknown). Key path and
  /// message go through printable(). The error is reported in the origin of `key_path` (the
  /// base file unless a layer above set that key or a map holding it).
  void add(const YAML::Mark& at, std::string key_path, std::string message);
  /// The same, in a given source (a layer's own read or parse error).
  void add_in(const Origin& origin, const YAML::Mark& at, std::string key_path,
              std::string message);
  /// Errors another Diagnostics found, as they are, in layer `layer` (a layer file's own).
  void add_found(int layer, std::vector<Error> errors);
  /// From now on `key_path` and everything below it come from `origin` (a layer replaced it).
  void set_origin(const std::string& key_path, Origin origin);
  /// Where `key_path`'s value came from: the nearest key at or above it that a layer set.
  const Origin& origin_of(std::string_view key_path) const;
  bool empty() const { return errors_.empty(); }
  /// The errors in layer order, then file order (by line, then column; stable for equal
  /// positions).
  std::vector<Error> take_sorted();

 private:
  Origin base_;
  std::vector<std::pair<std::string, Origin>> origins_;  ///< key path -> the layer that set it
  std::vector<std::pair<int, Error>> errors_;            ///< with the layer it was found in
};

}  // namespace contourd::yaml
