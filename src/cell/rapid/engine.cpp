// Engine: load (lex, parse, check, evaluate the data's initial values), and the program thread
// with the baton that passes between it and the caller's thread (engine.hpp, "Time and
// threads").
#include "contourd/cell/rapid/engine.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "ast.hpp"
#include "builtins.hpp"
#include "checker.hpp"
#include "errors.hpp"
#include "interpreter.hpp"
#include "interrupts.hpp"
#include "lexer.hpp"
#include "operators.hpp"
#include "parser.hpp"
#include "predefined.hpp"
#include "routines.hpp"
#include "types.hpp"

namespace contourd::cell::rapid {

struct Engine::Impl final : ProgramServices {
  TypeTable types;
  PredefinedData predefined{types};
  InterruptTable interrupts;
  std::vector<RoutineDef> host_routines;

  // The loaded program.
  std::string file;
  std::unique_ptr<Module> module;
  std::unique_ptr<RoutineTable> routines;  // the calls in `module` point into it
  std::vector<Value> module_data;
  std::vector<Value> predefined_data;
  std::unique_ptr<Interpreter> interpreter;

  // The program thread and the baton. `program_turn` says whose turn it is; everything else is
  // touched only by the thread whose turn it is (or under `m`).
  Host* host_ptr = nullptr;
  mutable std::mutex m;
  std::condition_variable cv;
  std::thread thread;
  bool program_turn = false;
  bool thread_done = true;
  bool stop_requested = false;
  Phase phase_ = Phase::not_started;
  std::string stop_message_;
  struct Wait {
    std::function<bool()> ready;
    double deadline_s = 0.0;
    bool interruptible = true;
    Wake wake = Wake::ready;
  } wait;

  // ---- ProgramServices (program thread) --------------------------------------------------
  Host& host() override { return *host_ptr; }

  Wake block(std::function<bool()> ready, double deadline_s, bool interruptible) override {
    wait = Wait{std::move(ready), deadline_s, interruptible, Wake::ready};
    {
      std::unique_lock lock(m);
      phase_ = Phase::waiting;
      program_turn = false;
      cv.notify_all();
      cv.wait(lock, [&] { return program_turn; });
      phase_ = Phase::running;
    }
    wait.ready = nullptr;
    if (stop_requested) return Wake::stop;
    return wait.wake;
  }

  void park(const std::string& message) override {
    host_ptr->log(message);
    std::unique_lock lock(m);
    phase_ = Phase::stopped;
    stop_message_ = message;
    program_turn = false;
    cv.notify_all();
    cv.wait(lock, [&] { return program_turn && stop_requested; });
  }

  void program_thread() {
    std::string ended;
    try {
      interpreter->run_main();
      ended = "Program ended: PROC main returned";
    } catch (const StopUnwind&) {
      ended = "Program stopped by Engine::stop()";
    } catch (const ExitProgram& e) {
      ended = "Program ended: " + e.message;
    } catch (const std::exception& e) {
      ended = std::string("40001 Execution error: internal error of the RAPID engine: ") + e.what();
      host_ptr->log(ended);
    }
    std::unique_lock lock(m);
    phase_ = Phase::stopped;
    if (stop_message_.empty()) stop_message_ = ended;
    thread_done = true;
    program_turn = false;
    cv.notify_all();
  }

  // ---- caller's thread -------------------------------------------------------------------
  /// Gives the program the baton and waits until it hands it back (it waits or ends).
  void hand_to_program() {
    std::unique_lock lock(m);
    program_turn = true;
    cv.notify_all();
    cv.wait(lock, [&] { return !program_turn; });
  }

  void stop() {
    if (!thread.joinable()) return;
    bool done;
    {
      std::lock_guard lock(m);
      done = thread_done;
      stop_requested = true;
    }
    if (!done) hand_to_program();
    thread.join();
    std::lock_guard lock(m);
    stop_requested = false;
    phase_ = Phase::stopped;
    if (stop_message_.empty()) stop_message_ = "Program stopped by Engine::stop()";
  }

  // ---- loading ---------------------------------------------------------------------------
  std::vector<Diagnostic> evaluate_data(Interpreter& evaluator) {
    std::vector<Diagnostic> diags;
    auto diag = [&](Pos at, std::string message) {
      diags.push_back({file, at.line, at.column, std::move(message)});
    };
    auto what = [](const RapidError& e) { return errnum_name(e.errnum()) + ": " + e.detail(); };

    // dims, then the initial value; `slots` holds the routine data evaluated so far.
    auto evaluate = [&](DataDecl& d, std::vector<Value>* slots) -> bool {
      d.dim_sizes.clear();
      for (const ExprPtr& dim : d.dims) {
        try {
          const double n = as_double(evaluator.evaluate_constant(*dim, slots));
          if (!is_integer(n) || n < 1 || n > 100000) {
            diag(dim->pos,
                 "an array dimension must be an integer 1 ... 100000, not " + std::to_string(n));
            return false;
          }
          d.dim_sizes.push_back(static_cast<int>(n));
        } catch (const RapidError& e) {
          diag(dim->pos, "cannot evaluate the dimension: " + what(e));
          return false;
        }
      }
      Value v = types.default_value(*d.type.type, d.dim_sizes);
      if (d.init) {
        try {
          const Value init = evaluator.evaluate_constant(*d.init, slots);
          if (!same_shape(init, v)) {
            diag(d.init->pos, "the initial value of " + d.name + " does not fit its array size");
            return false;
          }
          assign(v, init);
        } catch (const RapidError& e) {
          diag(d.init->pos, "cannot evaluate the initial value of " + d.name + ": " + what(e));
          return false;
        }
      }
      d.initial = std::move(v);
      return true;
    };

    std::map<const DataDecl*, bool> done;
    std::function<void(DataDecl&)> ensure = [&](DataDecl& d) {
      if (done.count(&d) != 0) return;
      done[&d] = true;
      for (const DataDecl* dep : d.depends_on) ensure(const_cast<DataDecl&>(*dep));
      if (evaluate(d, nullptr)) module_data[static_cast<std::size_t>(d.slot)] = d.initial;
    };
    for (DataDecl& d : module->data) ensure(d);
    for (auto& r : module->routines) {
      std::vector<Value> slots(static_cast<std::size_t>(std::max(r->frame_size, 0)));
      for (DataDecl& d : r->data) {
        if (evaluate(d, &slots)) slots[static_cast<std::size_t>(d.slot)] = d.initial;
      }
      r->error_filter_values.clear();
      for (const ExprPtr& e : r->error_filter) {
        try {
          const double n = as_double(evaluator.evaluate_constant(*e));
          r->error_filter_values.push_back(static_cast<int>(n));
        } catch (const RapidError& err) {
          diag(e->pos, "cannot evaluate the error number: " + what(err));
        }
      }
    }
    return diags;
  }

  static bool same_shape(const Value& a, const Value& b) {
    const auto* aa = std::get_if<Array>(&a.storage());
    const auto* ba = std::get_if<Array>(&b.storage());
    if ((aa == nullptr) != (ba == nullptr)) return false;
    if (aa == nullptr) return true;
    if (aa->elements.size() != ba->elements.size()) return false;
    for (std::size_t i = 0; i < aa->elements.size(); ++i) {
      if (!same_shape(aa->elements[i], ba->elements[i])) return false;
    }
    return true;
  }

  void reset_program_data() {
    for (DataDecl& d : module->data) {
      // VAR and CONST start again from their initial values; PERS keep theirs.
      if (d.kind != DataKind::persistent) module_data[static_cast<std::size_t>(d.slot)] = d.initial;
    }
    interrupts.clear();
  }
};

namespace {

RoutineDef host_def(RoutineSpec spec, HostFunction fn, const TypeTable& types) {
  RoutineDef def;
  def.spec = std::move(spec);
  def.fn = std::move(fn);
  def.host = true;
  RoutineTable probe;  // resolves the types now, so that a bad spec fails where it is added
  RoutineDef copy = def;
  probe.add(std::move(copy), types);
  return def;
}

}  // namespace

Engine::Engine() : impl_(std::make_unique<Impl>()) {}

Engine::~Engine() { stop(); }

void Engine::add_instruction(RoutineSpec spec, HostInstruction fn) {
  if (spec.returns) {
    throw std::invalid_argument("add_instruction(" + spec.name +
                                "): an instruction returns nothing");
  }
  HostFunction wrapped = [f = std::move(fn)](Arguments& a, CallContext& c) {
    f(a, c);
    return Value{};
  };
  for (const RoutineDef& d : impl_->host_routines) {
    if (iequals(d.spec.name, spec.name)) {
      throw std::invalid_argument("host routine " + spec.name + " is added twice");
    }
  }
  impl_->host_routines.push_back(host_def(std::move(spec), std::move(wrapped), impl_->types));
}

void Engine::add_function(RoutineSpec spec, HostFunction fn) {
  if (!spec.returns) {
    throw std::invalid_argument("add_function(" + spec.name + "): a function needs `returns`");
  }
  for (const RoutineDef& d : impl_->host_routines) {
    if (iequals(d.spec.name, spec.name)) {
      throw std::invalid_argument("host routine " + spec.name + " is added twice");
    }
  }
  impl_->host_routines.push_back(host_def(std::move(spec), std::move(fn), impl_->types));
}

std::vector<Diagnostic> Engine::load(std::string_view source, const std::string& file) {
  Impl& d = *impl_;
  d.stop();
  d.interpreter.reset();
  d.module.reset();
  d.routines.reset();
  d.module_data.clear();
  d.phase_ = Phase::not_started;
  d.stop_message_.clear();
  d.file = file;

  LexResult lex = tokenize(source, file);
  ParseResult parsed = parse(lex.tokens, file);
  std::vector<Diagnostic> diags = std::move(lex.diagnostics);
  diags.insert(diags.end(), parsed.diagnostics.begin(), parsed.diagnostics.end());
  auto by_position = [](std::vector<Diagnostic>& v) {
    std::stable_sort(v.begin(), v.end(), [](const Diagnostic& a, const Diagnostic& b) {
      return a.line != b.line ? a.line < b.line : a.column < b.column;
    });
  };
  if (!parsed.module) {
    by_position(diags);
    return diags;
  }

  auto routines = std::make_unique<RoutineTable>();
  d.interrupts.clear();
  add_builtins(*routines, BuiltinEnv{d.types, d.interrupts});
  for (const RoutineDef& h : d.host_routines) routines->add(h, d.types);

  std::vector<Diagnostic> checked =
      check_module(*parsed.module, d.types, *routines, d.predefined, file);
  diags.insert(diags.end(), checked.begin(), checked.end());
  if (!diags.empty()) {
    by_position(diags);
    return diags;
  }

  d.module = std::move(parsed.module);
  d.routines = std::move(routines);
  d.module_data.assign(d.module->data.size(), Value{});
  d.predefined_data.clear();
  for (std::size_t i = 0; i < d.predefined.size(); ++i) {
    d.predefined_data.push_back(d.predefined.at(static_cast<int>(i)).value);
  }
  Interpreter evaluator(*d.module, d.types, d.module_data, d.predefined_data, d.interrupts, d,
                        file);
  diags = d.evaluate_data(evaluator);
  if (!diags.empty()) {
    by_position(diags);
    d.module.reset();
    d.routines.reset();
    d.module_data.clear();
  }
  return diags;
}

void Engine::start(Host& host) {
  Impl& d = *impl_;
  if (!d.module) throw std::logic_error("Engine::start: no module is loaded");
  if (d.phase_ == Phase::running || d.phase_ == Phase::waiting) {
    throw std::logic_error("Engine::start: the program is running; stop() it first");
  }
  d.stop();
  d.reset_program_data();
  d.host_ptr = &host;
  d.interpreter = std::make_unique<Interpreter>(*d.module, d.types, d.module_data,
                                                d.predefined_data, d.interrupts, d, d.file);
  {
    std::lock_guard lock(d.m);
    d.phase_ = Phase::running;
    d.stop_message_.clear();
    d.stop_requested = false;
    d.thread_done = false;
    d.program_turn = true;
  }
  d.thread = std::thread([&d] { d.program_thread(); });
  std::unique_lock lock(d.m);
  d.cv.wait(lock, [&] { return !d.program_turn; });
}

bool Engine::step() {
  Impl& d = *impl_;
  {
    std::lock_guard lock(d.m);
    if (d.phase_ != Phase::waiting) return false;
  }
  // The program thread is blocked until the baton comes back: its wait is ours to read.
  Impl::Wait& w = d.wait;
  const double now = d.host_ptr->now_s();
  const std::optional<double> due = w.interruptible ? d.interrupts.next_due() : std::nullopt;
  if (due && *due <= now && *due <= w.deadline_s) {
    w.wake = ProgramServices::Wake::interrupt;  // the interrupt came first
  } else if (w.ready && w.ready()) {
    w.wake = ProgramServices::Wake::ready;
  } else if (now >= w.deadline_s) {
    w.wake = ProgramServices::Wake::timed_out;
  } else {
    return false;
  }
  d.hand_to_program();
  return true;
}

Phase Engine::phase() const {
  std::lock_guard lock(impl_->m);
  return impl_->phase_;
}

std::optional<double> Engine::wake_time_s() const {
  const Impl& d = *impl_;
  std::lock_guard lock(d.m);
  if (d.phase_ != Phase::waiting) return std::nullopt;
  std::optional<double> t;
  if (std::isfinite(d.wait.deadline_s)) t = d.wait.deadline_s;
  if (d.wait.interruptible) {
    if (const auto due = d.interrupts.next_due(); due && (!t || *due < *t)) t = due;
  }
  return t;
}

const std::string& Engine::stop_message() const {
  static const std::string none;
  std::lock_guard lock(impl_->m);
  return impl_->phase_ == Phase::stopped ? impl_->stop_message_ : none;
}

void Engine::stop() { impl_->stop(); }

const Value* Engine::data(std::string_view name) const {
  const Impl& d = *impl_;
  if (d.module) {
    for (const DataDecl& decl : d.module->data) {
      if (iequals(decl.name, name)) return &d.module_data[static_cast<std::size_t>(decl.slot)];
    }
  }
  const int p = d.predefined.find(name);
  if (p >= 0 && static_cast<std::size_t>(p) < d.predefined_data.size()) {
    return &d.predefined_data[static_cast<std::size_t>(p)];
  }
  if (p >= 0) return &d.predefined.at(p).value;
  return nullptr;
}

std::optional<Value> Engine::default_value(std::string_view type) const {
  const Type* t = impl_->types.find(type);
  if (t == nullptr) return std::nullopt;
  return impl_->types.default_value(*t);
}

}  // namespace contourd::cell::rapid
