// The RAPID program's digital outputs: AliasIO binds a signaldo to a signal of the virtual
// controller's I/O configuration (--digital-output, doContourSync by default; any other name
// raises ERR_ALIASIO_DEF), SetDO and PulseDO set it. Every change of level is recorded with its
// controller time (RapidController::output_events), so that tests see the sync pulses.
#include <algorithm>
#include <string>

#include "rapid_routines.hpp"

namespace contourd::cell {
namespace {

/// RAPID's default pulse length of PulseDO, s.
constexpr double default_pulse_s = 0.2;

const std::string& signal_of(RapidWorld& w, const Value& signal, CallContext& ctx) {
  const int id = signal.as_handle().id;
  if (id < 0 || id >= static_cast<int>(w.digital_outputs.size())) {
    ctx.raise(ErrorCode::ERR_ALIASIO_DEF, "the signal variable is not bound to a signal (AliasIO)");
  }
  return w.digital_outputs[static_cast<std::size_t>(id)];
}

void alias_io(RapidWorld& w, Arguments& args, CallContext& ctx) {
  const Value& from = args.get("FromSignal");
  if (from.type() != "string") {
    ctx.raise(ErrorCode::ERR_ALIASIO_TYPE, "AliasIO FromSignal: the cell takes a signal name");
  }
  if (args.ref("ToSignal").type() != "signaldo") {
    ctx.raise(ErrorCode::ERR_ALIASIO_TYPE, "AliasIO ToSignal: the cell has digital outputs only");
  }
  const std::string& name = from.as_string();
  const auto it = std::find(w.digital_outputs.begin(), w.digital_outputs.end(), name);
  if (it == w.digital_outputs.end()) {
    ctx.raise(ErrorCode::ERR_ALIASIO_DEF,
              "no digital output '" + name + "' in the I/O configuration");
  }
  args.ref("ToSignal").as_handle().id = static_cast<int>(it - w.digital_outputs.begin());
}

}  // namespace

void RapidWorld::set_output(const std::string& signal, bool high, double t_s) {
  bool& level = output_level[signal];
  if (level == high) return;
  level = high;
  output_events.push_back(OutputEvent{t_s, signal, high});
}

void RapidWorld::end_pulses(double t_s) {
  for (auto it = pulses.begin(); it != pulses.end();) {
    if (it->end_s <= t_s + 1e-9) {
      set_output(it->signal, false, it->end_s);
      it = pulses.erase(it);
    } else {
      ++it;
    }
  }
}

void add_io_routines(rapid::Engine& engine, RapidWorld& w) {
  add_world_instructions(engine, w, {{"AliasIO", alias_io}});
  engine.add_instruction(world_spec("SetDO"), [&w](Arguments& a, CallContext& c) {
    if (a.present("SDelay")) c.raise(ErrorCode::ERR_ARGVALERR, "SetDO \\SDelay: not in the cell");
    const std::string& signal = signal_of(w, a.get("Signal"), c);
    w.pulses.erase(std::remove_if(w.pulses.begin(), w.pulses.end(),
                                  [&](const RapidWorld::Pulse& p) { return p.signal == signal; }),
                   w.pulses.end());
    const Value& value = a.get("Value");
    const double level = std::holds_alternative<float>(value.storage()) ||
                                 std::holds_alternative<double>(value.storage())
                             ? number(value)
                             : 0.0;
    w.set_output(signal, level != 0.0, c.host().now_s());
  });
  engine.add_instruction(world_spec("PulseDO"), [&w](Arguments& a, CallContext& c) {
    const std::string& signal = signal_of(w, a.get("Signal"), c);
    const double length = a.present("PLength") ? number(a.get("PLength")) : default_pulse_s;
    if (!(length >= 0.001 && length <= 2000.0)) {
      c.raise(ErrorCode::ERR_ARGVALERR, "PulseDO \\PLength: 0.001 to 2000 s");
    }
    const double now = c.host().now_s();
    // A pulse on an output that is already high: it stays high, the new pulse ends it.
    w.set_output(signal, true, now);
    w.pulses.erase(std::remove_if(w.pulses.begin(), w.pulses.end(),
                                  [&](const RapidWorld::Pulse& p) { return p.signal == signal; }),
                   w.pulses.end());
    w.pulses.push_back(RapidWorld::Pulse{signal, now + length});
  });
}

}  // namespace contourd::cell
