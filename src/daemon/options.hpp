#pragma once
// contourd's command line.
#include <string>

#include "contourd/util/result.hpp"

namespace contourd::daemon {

enum class Action { run, check_config, version, help };

struct Options {
  Action action = Action::help;
  std::string config_path;
  bool dry_run = false;
};

/// Parses argv, or says what is wrong with it.
util::Result<Options> parse_options(int argc, char** argv);

const char* usage_text();

/// Exit statuses (documented in --help).
inline constexpr int exit_ok = 0;
inline constexpr int exit_fatal = 1;
inline constexpr int exit_invalid_config = 2;

}  // namespace contourd::daemon
