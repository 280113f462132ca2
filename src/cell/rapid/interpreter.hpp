#pragma once
// Executes a checked module on the program thread: statements, expressions, calls (the module's
// routines and the built-in / host ones through one calling convention), ERROR handlers (RETRY,
// TRYNEXT, RETURN, RAISE, propagation to the caller's handler), UNDO handlers, TRAPs at
// statement boundaries and during waits. What it needs from the engine (the host, the hand-over
// of the baton when the program waits or stops) is ProgramServices.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ast.hpp"
#include "contourd/cell/rapid/engine.hpp"
#include "errors.hpp"
#include "interrupts.hpp"
#include "predefined.hpp"
#include "routines.hpp"
#include "types.hpp"

namespace contourd::cell::rapid {

class ProgramServices {
 public:
  virtual ~ProgramServices() = default;
  virtual Host& host() = 0;
  enum class Wake : std::uint8_t { ready, timed_out, interrupt, stop };
  /// Hands the baton to the caller until `ready` holds or `deadline_s` passes, or, when
  /// `interruptible`, until an interrupt is due; or until the program is stopped.
  virtual Wake block(std::function<bool()> ready, double deadline_s, bool interruptible) = 0;
  /// The program stops here (an error no handler takes, a fatal error): `message` goes to the
  /// event log and stop_message(); returns once Engine::stop() has been called.
  virtual void park(const std::string& message) = 0;
};

/// Thrown on the program thread when the program is stopped: unwinds the call chain, running
/// each routine's UNDO handler.
struct StopUnwind {};

/// EXIT: the program ends (UNDO handlers run on the way out).
struct ExitProgram {
  std::string message;
};

class Interpreter {
 public:
  Interpreter(const Module& module, const TypeTable& types, std::vector<Value>& module_data,
              std::vector<Value>& predefined_data, InterruptTable& interrupts,
              ProgramServices& services, std::string file);

  /// Runs PROC main; returns when it ends, throws StopUnwind or ExitProgram.
  void run_main();

  /// Load time: the value of a constant expression (names are module or predefined CONSTs, or
  /// the slots of `frame_slots`, the routine data evaluated so far).
  Value evaluate_constant(const Expr& e, std::vector<Value>* frame_slots = nullptr);

  /// The controller's "No Of Retry": RETRY re-executes a failing instruction at most this often,
  /// then ERR_EXCRTYMAX goes to the caller.
  static constexpr int max_retries = 4;
  /// Deeper calls (runaway recursion) stop the program.
  static constexpr std::size_t max_call_depth = 200;

 private:
  struct Frame;
  enum class Flow : std::uint8_t { next, returned, retry, trynext };
  enum class Outcome : std::uint8_t { retry, trynext, returned };
  struct Propagation {
    int errnum;
    std::string detail;
  };
  class CallArguments;
  class Context;

  // statements
  Flow exec_block(const Block& b, Frame& f);
  Flow exec(const Stmt& s, Frame& f);
  Flow run(const Stmt& s, Frame& f);
  Flow run_for(const Stmt& s, Frame& f);
  Flow run_test(const Stmt& s, Frame& f);
  Flow run_raise(const Stmt& s, Frame& f);
  // errors
  Outcome on_error(const RapidError& e, const Stmt& s, Frame& f);
  bool handled_from(std::size_t frame_index, int errnum) const;
  static bool can_handle(const Frame& f, int errnum);
  [[noreturn]] void stop_here(const std::string& what, const Stmt& s, const Frame& f);
  [[noreturn]] void propagate_from_handler(int errnum, const std::string& detail, const Stmt& s,
                                           Frame& f);
  void run_undo(Frame& f);
  // calls
  std::optional<Value> run_routine(const Routine& r, Frame& f);
  std::optional<Value> call_routine(const Routine& r, const std::vector<Argument>& args,
                                    Frame& caller);
  Value call_builtin(const RoutineDef& d, const std::vector<Argument>& args, Frame& caller);
  void init_routine_data(const Routine& r, Frame& f);
  // interrupts and waits
  void serve_interrupts();
  void run_trap(const Routine& trap, int intnum);
  CallContext::Outcome wait(std::function<bool()> ready, double deadline_s);
  // expressions
  Value eval(const Expr& e, Frame& f);
  Value* ref(const Expr& e, Frame& f);
  Value aggregate(const Expr& e, Frame& f);
  std::size_t index_of(const Value& v, std::size_t size) const;

  std::string where(const Stmt& s, const Frame& f) const;

  const Module& module_;
  const TypeTable& types_;
  std::vector<Value>& module_data_;
  std::vector<Value>& predefined_data_;
  InterruptTable& interrupts_;
  ProgramServices& services_;
  std::string file_;
  std::vector<Frame*> stack_;
  Value errno_;
  Value intno_;
  bool in_trap_ = false;
  bool stopping_ = false;
  int undo_depth_ = 0;
};

}  // namespace contourd::cell::rapid
