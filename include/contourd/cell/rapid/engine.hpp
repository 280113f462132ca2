#pragma once
// The RAPID engine: loads a module (parse + static check like the controller's "check program"),
// runs its `main`, and calls back into the world for everything the program does outside itself.
// The world (sockets, motion, I/O, the event log, the passing of time) is the virtual cell's: it
// registers those instructions and functions as host routines and provides the Host (clock, log).
// The engine itself knows only the language and the pure built-ins (arithmetic, strings, rawbytes,
// conversions, pose math, clock data, interrupts).
//
// Time and threads: the program runs on a thread of the engine's, but never at the same time as
// the caller's thread (the cell's simulation loop): a baton passes between the two. start() and
// step() hand it to the program and return once the program waits (CallContext::wait: WaitTime,
// MoveL with a full queue, SocketReceive, ...) or stops. Between two step() calls the world
// changes (time passes, a frame arrives); step() checks on the caller's thread whether the wait
// is over (its condition holds, its deadline has passed, or an interrupt is due) and only then
// lets the program run. A run is therefore deterministic for one sequence of host events.
//
// Contract for the cell (src/cell/rapid_controller.*) and the engine (src/cell/rapid/*.cpp).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "contourd/cell/rapid/value.hpp"

namespace contourd::cell::rapid {

/// RAPID error numbers (ERRNO) the engine and the cell's routines raise, with RAPID's names.
enum class ErrorCode : int {
  ERR_ALIASIO_DEF,
  ERR_ALIASIO_TYPE,
  ERR_ARGVALERR,
  ERR_DIVZERO,
  ERR_NUMOVERFLOW,
  ERR_OVERFLOW,  ///< ClkRead: the clock ran past 4294967 s
  ERR_OUTOFBND,  ///< array index or rawbytes index out of bounds
  ERR_STRTOOLONG,
  ERR_NOTINTVAL,  ///< an integer was required (DIV, MOD, index, \IntX)
  ERR_INT_NOTVAL,
  ERR_INT_MAXVAL,
  ERR_SOCK_CLOSED,
  ERR_SOCK_TIMEOUT,
  ERR_SOCK_ADDR_INVALID,
  ERR_SOCK_STATE,  ///< a socket instruction in the wrong socket state
  ERR_RCVDATA,
  // Added by the engine (appended: the values above keep their places).
  ERR_ALRDYCNT,    ///< CONNECT: the interrupt variable is already connected
  ERR_ARGNOTPER,   ///< an optional parameter that is not present was used
  ERR_EXCRTYMAX,   ///< RETRY: the maximum number of retries was exceeded
  ERR_ILLRAISE,    ///< RAISE: the error number is not 1..90 nor a predefined ERR_ constant
  ERR_UNKINO,      ///< ITimer, ISleep, IWatch: the interrupt is not connected
  ERR_UDPUC_COMM,  ///< EGM: no message from the sensor within EGMSetupUC's \CommTimeout
};
const char* to_string(ErrorCode e);

/// "file:line:column: message"
struct Diagnostic {
  std::string file;
  int line = 0;
  int column = 0;
  std::string message;
  std::string str() const;
};

/// How one parameter of a host routine is declared; the checker holds every call to it.
struct ParamSpec {
  std::string name;  ///< RAPID's argument name, e.g. "Socket", "Time", "ClientAddress"
  std::string type;  ///< "num", "string", "socketdev", "anytype", ...
  enum class Mode : std::uint8_t { in, var, pers, inout } mode = Mode::in;
  bool optional = false;      ///< \Name or \Name:=value
  bool is_switch = false;     ///< optional without a value (\ZeroSpeed)
  int alternative_group = 0;  ///< > 0: at most one optional argument of the group (\X|\Y|\Z)
};

struct RoutineSpec {
  std::string name;                    ///< "SocketReceive"
  std::vector<ParamSpec> params;       ///< in RAPID's order
  std::optional<std::string> returns;  ///< a function's return type; nullopt: an instruction
};

/// One call's arguments, evaluated by the engine, looked up by parameter name.
class Arguments {
 public:
  virtual ~Arguments() = default;
  virtual bool present(std::string_view name) const = 0;
  /// The value of `name` (a required one, or an optional one that is present()).
  virtual const Value& get(std::string_view name) const = 0;
  /// A VAR, INOUT or PERS parameter, written back to the caller's data.
  virtual Value& ref(std::string_view name) = 0;
};

class Host {
 public:
  virtual ~Host() = default;
  /// The controller's clock, s: simulated time in lockstep, the wall clock in realtime.
  virtual double now_s() = 0;
  /// One event log line (ErrWrite and TPWrite through the cell's routines; the engine's own
  /// message when an unhandled error stops the program).
  virtual void log(std::string_view line) = 0;
};

/// What a host routine may do beyond reading and writing its arguments.
class CallContext {
 public:
  virtual ~CallContext() = default;
  virtual Host& host() = 0;
  enum class Outcome : std::uint8_t { ready, timed_out };
  /// Waits until `ready()` holds (evaluated on the caller's thread by Engine::step) or until
  /// `deadline_s` has passed; the program's interrupts are served meanwhile. An empty `ready`
  /// waits for the deadline.
  virtual Outcome wait(std::function<bool()> ready, double deadline_s) = 0;
  /// Ends the call with this error; the ERROR handler of the calling routine (or of its callers)
  /// takes it, with ERRNO set.
  [[noreturn]] virtual void raise(ErrorCode code, std::string_view detail) = 0;
};

using HostInstruction = std::function<void(Arguments&, CallContext&)>;
using HostFunction = std::function<Value(Arguments&, CallContext&)>;

enum class Phase : std::uint8_t { not_started, running, waiting, stopped };

class Engine {
 public:
  Engine();
  ~Engine();  ///< stop()
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// Host routines; before load(), so that the checker knows them.
  void add_instruction(RoutineSpec spec, HostInstruction fn);
  void add_function(RoutineSpec spec, HostFunction fn);

  /// Parses and checks `source` (called `file` in diagnostics). Empty: loaded. Otherwise every
  /// problem found, in file order, and nothing is loaded.
  std::vector<Diagnostic> load(std::string_view source, const std::string& file);

  /// Runs `main` until it first waits or stops.
  void start(Host& host);
  /// If the program's wait is over, runs it until it waits again or stops; else returns at once.
  /// Returns true when the program ran.
  bool step();
  Phase phase() const;
  /// When the current wait times out at the latest (host time); nullopt when not waiting on a
  /// deadline (or an interrupt timer is earlier: that time).
  std::optional<double> wake_time_s() const;
  /// Why the program stopped ("" unless phase() == stopped).
  const std::string& stop_message() const;
  /// Stops the program: its pending wait ends, the UNDO handlers of the routines on its call
  /// chain run (as when the program pointer is moved to main), the program thread ends.
  void stop();

  /// A module-level data object by name, case-insensitive (the cell and tests read CONSTs).
  const Value* data(std::string_view name) const;
  /// The value a VAR of `type` starts with (numbers 0, strings "", records of those, handles
  /// -1), for host functions that build records (CRobT's robtarget). Unknown type: nullopt.
  std::optional<Value> default_value(std::string_view type) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace contourd::cell::rapid
