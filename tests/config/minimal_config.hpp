#pragma once
// The smallest valid configuration (only the required keys) and a helper to break it in one
// place. Line numbers matter: the error tests compute line:column against this text.
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "contourd/config/loader.hpp"

namespace contourd::config::test {

inline constexpr std::string_view minimal_yaml =
    "cycle:\n"                                                        //  1
    "  period_s: 0.15\n"                                              //  2
    "control:\n"                                                      //  3
    "  dz: {P: 0.25, I: 0, D: 0, output_limit_mm: 3}\n"               //  4
    "  theta_x: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n"         //  5
    "  theta_y: {P: 0.25, I: 0, D: 0, output_limit_deg: 2}\n"         //  6
    "motion:\n"                                                       //  7
    "  mode: shared\n"                                                //  8
    "  v_max_mm_s: 100\n"                                             //  9
    "sensors:\n"                                                      // 10
    "  channels:\n"                                                   // 11
    "    dz: {index: 0, calibration: [[0, -15], [3300, 15]]}\n"       // 12
    "    theta_x: {index: 1, calibration: [[0, -30], [3300, 30]]}\n"  // 13
    "    theta_y: {index: 2, calibration: [[0, -30], [3300, 30]]}\n"  // 14
    "robot:\n"                                                        // 15
    "  host: 127.0.0.1\n"                                             // 16
    "sync:\n"                                                         // 17
    "  source: timer\n";                                              // 18

/// minimal_yaml with the one occurrence of `from` replaced by `to`.
inline std::string minimal_with(std::string_view from, std::string_view to) {
  std::string text(minimal_yaml);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in minimal_yaml";
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "'" << from << "' is not unique";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// minimal_yaml followed by `tail` (which starts at line 19).
inline std::string minimal_plus(std::string_view tail) {
  return std::string(minimal_yaml) + std::string(tail);
}

/// Loads `yaml` as "t.yaml"; checks that no Config came back and returns all messages.
inline std::string errors_of(std::string_view yaml) {
  const LoadResult r = load_string(yaml, "t.yaml");
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.error().all.empty());
  return r.error().str();
}

}  // namespace contourd::config::test
