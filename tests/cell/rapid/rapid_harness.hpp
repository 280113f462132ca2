#pragma once
// Test harness for the RAPID engine: a Host with a manual clock that keeps the event log lines,
// and a runner that loads a program and drives it (start, then step at each wake time) until it
// stops.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "contourd/cell/rapid/engine.hpp"
#include "rapid/errors.hpp"

namespace contourd::cell::rapid::testing {

class FakeHost : public Host {
 public:
  double now_s() override { return time_s; }
  void log(std::string_view line) override { lines.emplace_back(line); }
  double time_s = 0.0;
  std::vector<std::string> lines;
};

inline std::string join(const std::vector<Diagnostic>& diags) {
  std::string s;
  for (const Diagnostic& d : diags) s += d.str() + "\n";
  return s;
}

inline std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

/// A program and its engine. `load` must succeed; `run` drives the program to its end, moving
/// the clock to each wake time, at most `max_steps` times.
struct Program {
  FakeHost host;
  Engine engine;

  ::testing::AssertionResult load(const std::string& source, const std::string& file = "t.mod") {
    const std::vector<Diagnostic> diags = engine.load(source, file);
    if (diags.empty()) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << join(diags);
  }

  /// Moves the clock to the next wake time (if it is later) and steps once.
  bool advance() {
    if (const std::optional<double> t = engine.wake_time_s(); t && *t > host.time_s) {
      host.time_s = *t;
    }
    return engine.step();
  }

  /// Starts the program (unless it is waiting already) and steps it to its end.
  void run(int max_steps = 10000) {
    if (engine.phase() != Phase::waiting) engine.start(host);
    for (int i = 0; i < max_steps && engine.phase() == Phase::waiting; ++i) {
      if (!advance() && !engine.wake_time_s()) break;  // waits on a condition that never holds
    }
  }

  float num(const std::string& name) const { return get(name).as_num(); }
  double dnum(const std::string& name) const { return get(name).as_dnum(); }
  bool boolean(const std::string& name) const { return get(name).as_bool(); }
  std::string string(const std::string& name) const { return get(name).as_string(); }
  const Value& get(const std::string& name) const {
    const Value* v = engine.data(name);
    if (v == nullptr) throw std::runtime_error("no data " + name);
    return *v;
  }
};

/// A module around `body` (routine data and statements of main) and `decls` (module data and
/// routines after main).
inline std::string module(const std::string& decls, const std::string& main_body) {
  return "MODULE T\n" + decls + "\n  PROC main()\n" + main_body + "\n  ENDPROC\nENDMODULE\n";
}

/// The ERRNO value of an error code, as a RAPID num.
inline float errnum(ErrorCode c) { return static_cast<float>(errnum_of(c)); }

/// Loads `src` and runs it until `main` returns; the test fails (fatally) otherwise.
inline void run_to_end(Program& p, const std::string& src) {
  ASSERT_TRUE(p.load(src));
  p.run();
  ASSERT_EQ(p.engine.phase(), Phase::stopped);
  ASSERT_EQ(p.engine.stop_message(), "Program ended: PROC main returned") << join(p.host.lines);
}

}  // namespace contourd::cell::rapid::testing
