#pragma once
// What the bench's robot stand-ins (paced_robot, paced_egm_robot) share: reading a positive
// number from the command line and stopping on SIGINT/SIGTERM.
#include <csignal>
#include <cstdlib>

namespace contourd::bench {

inline volatile std::sig_atomic_t stop_requested = 0;

/// SIGINT and SIGTERM set stop_requested; the stand-in's loop ends and writes its record.
inline void stop_on_signals() {
  struct sigaction sa {};
  sa.sa_handler = [](int) { stop_requested = 1; };
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

/// `text` as a number in (0, 1e6), into `out`.
inline bool parse_positive(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0' && out > 0.0 && out < 1e6;
}

}  // namespace contourd::bench
