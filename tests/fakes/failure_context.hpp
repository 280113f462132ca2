#pragma once
// What a failing test prints beside its assertion: the machine's load, so that a test failing
// only on a busy machine can be told apart from a regression (tools/harness/failure_context.py
// does the same for the Python tests).
#include <string>

namespace contourd::fakes {

/// "load average a / b / c (1 / 5 / 15 min) on N CPUs; busiest: name %, ..."
std::string machine_load();

/// The last `lines` lines of `text`.
std::string tail(const std::string& text, int lines);

}  // namespace contourd::fakes
