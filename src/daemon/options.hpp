#pragma once
// contourd's command line.
#include <string>

#include "contourd/config/loader.hpp"
#include "contourd/util/result.hpp"

namespace contourd::daemon {

enum class Action { run, check_config, print_config, make_token, version, help };

struct Options {
  Action action = Action::help;
  /// The configuration file and the overlays and settings above it (--overlay, --set), in the
  /// order given; SIGHUP reads them all again.
  config::Sources config;
  bool dry_run = false;
  std::string token_path;  ///< --make-token FILE
};

/// Parses argv, or says what is wrong with it.
util::Result<Options> parse_options(int argc, char** argv);

const char* usage_text();

/// Exit statuses (documented in --help).
inline constexpr int exit_ok = 0;
inline constexpr int exit_fatal = 1;
inline constexpr int exit_invalid_config = 2;

}  // namespace contourd::daemon
