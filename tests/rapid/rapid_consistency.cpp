#include "rapid_consistency.hpp"

#include <cctype>
#include <functional>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "abb_world.hpp"
#include "contourd/cell/rapid/engine.hpp"
#include "contourd/protocol/frames.hpp"
#include "rapid/ast.hpp"
#include "rapid/lexer.hpp"
#include "rapid/parser.hpp"

namespace contourd::rapid_check {
namespace {

namespace p = contourd::protocol;
namespace r = contourd::cell::rapid;

std::string show(double v) {
  std::ostringstream out;
  out << std::setprecision(12) << v;
  return out.str();
}

std::string where(const r::Stmt& s) { return "line " + std::to_string(s.pos.line) + ": "; }

/// The module as the engine loaded it (for the CONSTs' values) and its syntax tree (for the
/// calls and their arguments).
struct Module {
  r::Engine engine;
  std::unique_ptr<r::Module> tree;

  const r::DataDecl* constant(const std::string& name) const {
    for (const r::DataDecl& d : tree->data) {
      if (lower(d.name) == lower(name) && d.kind == r::DataKind::constant) return &d;
    }
    return nullptr;
  }

  /// A CONST's numeric value as the engine loaded it.
  std::optional<double> constant_value(const std::string& name) const {
    if (constant(name) == nullptr) return std::nullopt;
    const r::Value* v = engine.data(name);
    if (v == nullptr) return std::nullopt;
    if (const float* f = std::get_if<float>(&v->storage())) return *f;
    if (const double* d = std::get_if<double>(&v->storage())) return *d;
    return std::nullopt;
  }

  /// A start index or a byte count: literals, CONSTs and + - * /.
  std::optional<double> evaluate(const r::Expr& e) const {
    switch (e.kind) {
      case r::Expr::Kind::number:
        return e.number;
      case r::Expr::Kind::name:
        return constant_value(e.text);
      case r::Expr::Kind::unary: {
        const auto v = evaluate(*e.children[0]);
        if (!v || (e.op != r::Op::minus && e.op != r::Op::plus)) return std::nullopt;
        return e.op == r::Op::minus ? -*v : *v;
      }
      case r::Expr::Kind::binary: {
        const auto a = evaluate(*e.children[0]);
        const auto b = evaluate(*e.children[1]);
        if (!a || !b) return std::nullopt;
        switch (e.op) {
          case r::Op::plus:
            return *a + *b;
          case r::Op::minus:
            return *a - *b;
          case r::Op::times:
            return *a * *b;
          case r::Op::divide:
            if (*b == 0) return std::nullopt;
            return *a / *b;
          default:
            return std::nullopt;
        }
      }
      default:
        return std::nullopt;
    }
  }
};

/// An expression as written, lower case and without spaces: "last_target.trans.x",
/// "float_bits{1}".
std::string text_of(const r::Expr& e) {
  switch (e.kind) {
    case r::Expr::Kind::name:
      return lower(e.text);
    case r::Expr::Kind::component:
      return text_of(*e.children[0]) + "." + lower(e.text);
    case r::Expr::Kind::index: {
      std::string s = text_of(*e.children[0]) + "{";
      for (std::size_t i = 1; i < e.children.size(); ++i) {
        s += (i > 1 ? "," : "") + text_of(*e.children[i]);
      }
      return s + "}";
    }
    case r::Expr::Kind::number:
      return show(e.number);
    case r::Expr::Kind::binary:
      return text_of(*e.children[0]) + lower(r::to_string(e.op)) + text_of(*e.children[1]);
    default:
      return "?";
  }
}

std::vector<const r::Argument*> positional(const r::Stmt& call) {
  std::vector<const r::Argument*> out;
  for (const r::Argument& a : call.args) {
    if (!a.optional) out.push_back(&a);
  }
  return out;
}

const r::Argument* optional_arg(const r::Stmt& call, std::string_view name) {
  for (const r::Argument& a : call.args) {
    if (a.optional && lower(a.name) == name) return &a;
  }
  return nullptr;
}

/// Every procedure call named `name` (lower case), in file order, handlers included.
std::vector<const r::Stmt*> calls_of(const r::Module& m, std::string_view name) {
  std::vector<const r::Stmt*> out;
  std::function<void(const r::Block&)> walk = [&](const r::Block& b) {
    for (const r::StmtPtr& s : b) {
      if (s->kind == r::Stmt::Kind::call && lower(s->name) == name) out.push_back(s.get());
      for (const r::Block& inner : s->blocks) walk(inner);
      for (const r::TestCase& c : s->cases) walk(c.body);
    }
  };
  for (const auto& routine : m.routines) {
    walk(routine->body);
    walk(routine->error_handler);
    walk(routine->undo_handler);
  }
  return out;
}

/// Every expression of the module, in file order.
void for_each_expr(const r::Module& m, const std::function<void(const r::Expr&)>& fn) {
  std::function<void(const r::Expr&)> expr = [&](const r::Expr& e) {
    fn(e);
    for (const r::ExprPtr& c : e.children) expr(*c);
    for (const r::Argument& a : e.args) {
      if (a.value) expr(*a.value);
    }
  };
  std::function<void(const r::Block&)> walk = [&](const r::Block& b) {
    for (const r::StmtPtr& s : b) {
      for (const r::ExprPtr* e : {&s->target, &s->value, &s->from, &s->to, &s->step}) {
        if (*e) expr(**e);
      }
      for (const r::ExprPtr& c : s->conditions) expr(*c);
      for (const r::Argument& a : s->args) {
        if (a.value) expr(*a.value);
      }
      for (const r::Block& inner : s->blocks) walk(inner);
      for (const r::TestCase& c : s->cases) {
        for (const r::ExprPtr& v : c.values) expr(*v);
        walk(c.body);
      }
    }
  };
  for (const auto& routine : m.routines) {
    walk(routine->body);
    walk(routine->error_handler);
    walk(routine->undo_handler);
  }
}

const char* name_of(WireFormat f) { return f == WireFormat::udint ? "\\IntX:=UDINT" : "\\Float4"; }

void check_accesses(const Module& m, std::string_view instruction, bool value_first,
                    const std::vector<FieldAccess>& expected, std::vector<std::string>& problems) {
  const std::string what(instruction == "unpackrawbytes" ? "UnpackRawBytes" : "PackRawBytes");
  std::vector<int> uses(expected.size(), 0);
  for (const r::Stmt* call : calls_of(*m.tree, instruction)) {
    const std::vector<const r::Argument*> pos = positional(*call);
    if (pos.size() != 3) {
      problems.push_back(where(*call) + what + " with " + std::to_string(pos.size()) +
                         " positional arguments, expected 3");
      continue;
    }
    // UnpackRawBytes RawData, StartIndex, Value; PackRawBytes Value, RawData, StartIndex.
    const std::string buffer = text_of(*(value_first ? pos[1] : pos[0])->value);
    const r::Expr& start = *(value_first ? pos[2] : pos[1])->value;
    const std::string value = text_of(*(value_first ? pos[0] : pos[2])->value);
    std::size_t k = 0;
    while (k < expected.size() &&
           !(lower(expected[k].buffer) == buffer && lower(expected[k].value) == value)) {
      ++k;
    }
    if (k == expected.size()) {
      problems.push_back(where(*call) + what + " of '" + value + "' with '" + buffer +
                         "' is not a protocol v1.1 field access");
      continue;
    }
    const FieldAccess& e = expected[k];
    ++uses[k];
    if (optional_arg(*call, "network") != nullptr) {
      problems.push_back(where(*call) + e.field +
                         ": \\Network makes it big-endian, protocol v1.1 is little-endian");
    }
    const std::optional<double> index = m.evaluate(start);
    if (!index) {
      problems.push_back(where(*call) + e.field + ": cannot evaluate the start index '" +
                         text_of(start) + "' (use literals, CONSTs and + - * /)");
    } else if (*index - 1 != static_cast<double>(e.offset)) {
      problems.push_back(where(*call) + e.field + ": start index " + show(*index) +
                         " is byte offset " + show(*index - 1) + ", frames.hpp says " +
                         std::to_string(e.offset));
    }
    const r::Argument* intx = optional_arg(*call, "intx");
    const bool is_udint = intx != nullptr && intx->value && text_of(*intx->value) == "udint";
    const bool is_float4 = optional_arg(*call, "float4") != nullptr;
    const bool format_ok =
        e.format == WireFormat::udint ? (is_udint && !is_float4) : (is_float4 && intx == nullptr);
    if (!format_ok) {
      problems.push_back(where(*call) + e.field + ": expected " + name_of(e.format));
    }
  }
  for (std::size_t k = 0; k < expected.size(); ++k) {
    if (uses[k] != 1) {
      problems.push_back(expected[k].field + ": " + std::to_string(uses[k]) + " " + what +
                         " calls of '" + expected[k].value + "' with '" + expected[k].buffer +
                         "', expected exactly 1");
    }
  }
}

void check_constants(const Module& m, const std::vector<NamedConstant>& expected,
                     std::vector<std::string>& problems) {
  for (const NamedConstant& c : expected) {
    const std::optional<double> v = m.constant_value(c.rapid_name);
    if (!v) {
      problems.push_back("CONST " + c.rapid_name + " is missing");
    } else if (*v != c.value) {
      problems.push_back("CONST " + c.rapid_name + " is " + show(*v) + ", frames.hpp says " +
                         show(c.value));
    }
  }
}

// SocketReceive <client> \RawData:=<buffer> \ReadNoOfBytes:=<frame size> \Time:=<not WAIT_MAX>;
// and the length check RawBytesLen(<buffer>) <> <frame size>.
void check_receive(const Module& m, const ProtocolExpectations& expected,
                   std::vector<std::string>& problems) {
  const std::vector<const r::Stmt*> receives = calls_of(*m.tree, "socketreceive");
  if (receives.empty()) problems.push_back("no SocketReceive call");
  for (const r::Stmt* call : receives) {
    const r::Argument* raw = optional_arg(*call, "rawdata");
    const r::Argument* count = optional_arg(*call, "readnoofbytes");
    const r::Argument* time = optional_arg(*call, "time");
    if (raw == nullptr || !raw->value || text_of(*raw->value) != lower(expected.receive_buffer)) {
      problems.push_back(where(*call) +
                         "SocketReceive must use \\RawData:=" + expected.receive_buffer);
    }
    const std::optional<double> n =
        count && count->value ? m.evaluate(*count->value) : std::nullopt;
    if (!n || *n != static_cast<double>(expected.frame_size)) {
      problems.push_back(where(*call) + "SocketReceive must use \\ReadNoOfBytes:=" +
                         std::to_string(expected.frame_size) + " (frame size)");
    }
    // PROTOCOL.md: the receive is bounded by the watchdog, never WAIT_MAX.
    if (time == nullptr || !time->value) {
      problems.push_back(where(*call) +
                         "SocketReceive without \\Time waits 60 s (its default), not WATCHDOG_S");
    } else if (text_of(*time->value) == "wait_max") {
      problems.push_back(where(*call) +
                         "SocketReceive with \\Time:=WAIT_MAX never times out: the watchdog "
                         "needs WATCHDOG_S");
    }
  }
  bool length_checked = false;
  for_each_expr(*m.tree, [&](const r::Expr& e) {
    if (e.kind != r::Expr::Kind::binary || e.op != r::Op::not_equal) return;
    const r::Expr& l = *e.children[0];
    if (l.kind != r::Expr::Kind::call || lower(l.text) != "rawbyteslen" || l.args.size() != 1 ||
        !l.args[0].value || text_of(*l.args[0].value) != lower(expected.receive_buffer)) {
      return;
    }
    const std::optional<double> n = m.evaluate(*e.children[1]);
    if (n && *n == static_cast<double>(expected.frame_size)) length_checked = true;
  });
  if (!length_checked) {
    problems.push_back("no check RawBytesLen(" + expected.receive_buffer + ") <> " +
                       std::to_string(expected.frame_size));
  }
}

}  // namespace

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

ProtocolExpectations expectations_from_frames_hpp() {
  namespace c = p::command_offset;
  namespace s = p::status_offset;
  namespace t = p::path_offset;
  using enum WireFormat;
  ProtocolExpectations e;
  e.frame_size = p::frame_size;
  e.receive_buffer = "cmd_raw";
  e.constants = {
      {"FRAME_SIZE", static_cast<double>(p::frame_size)},
      {"COMMAND_MAGIC", static_cast<double>(p::command_magic)},
      {"STATUS_MAGIC", static_cast<double>(p::status_magic)},
      {"PATH_MAGIC", static_cast<double>(p::path_magic)},
      {"PATH_FLAGS", 0.0},
      {"SERVER_PORT", static_cast<double>(p::default_port)},
      {"FLAG_MOTION", static_cast<double>(p::flag_motion)},
      {"FLAG_STOP", static_cast<double>(p::flag_stop)},
      {"STATUS_MOVING", static_cast<double>(p::status_moving)},
      {"STATUS_WATCHDOG", static_cast<double>(p::status_watchdog)},
      {"STATUS_REJECTED", static_cast<double>(p::status_rejected)},
  };
  e.unpacks = {
      {"command magic", "cmd_raw", "cmd_magic", c::magic, udint},
      {"command seq", "cmd_raw", "cmd_seq", c::seq, udint},
      {"command flags", "cmd_raw", "cmd_flags", c::flags, udint},
      {"command ddx bits", "cmd_raw", "float_bits{1}", c::ddx, udint},
      {"command ddy bits", "cmd_raw", "float_bits{2}", c::ddy, udint},
      {"command ddz bits", "cmd_raw", "float_bits{3}", c::ddz, udint},
      {"command dz bits", "cmd_raw", "float_bits{4}", c::dz, udint},
      {"command dtheta_x bits", "cmd_raw", "float_bits{5}", c::dtheta_x, udint},
      {"command dtheta_y bits", "cmd_raw", "float_bits{6}", c::dtheta_y, udint},
      {"command move time bits", "cmd_raw", "float_bits{7}", c::move_time, udint},
      {"command ddx", "cmd_raw", "cmd_ddx", c::ddx, float4},
      {"command ddy", "cmd_raw", "cmd_ddy", c::ddy, float4},
      {"command ddz", "cmd_raw", "cmd_ddz", c::ddz, float4},
      {"command dz", "cmd_raw", "cmd_dz", c::dz, float4},
      {"command dtheta_x", "cmd_raw", "cmd_dtheta_x", c::dtheta_x, float4},
      {"command dtheta_y", "cmd_raw", "cmd_dtheta_y", c::dtheta_y, float4},
      {"command move time", "cmd_raw", "cmd_move_time", c::move_time, float4},
  };
  e.packs = {
      {"status magic", "status_raw", "STATUS_MAGIC", s::magic, udint},
      {"status seq", "status_raw", "status_seq", s::seq, udint},
      {"status x", "status_raw", "last_target.trans.x", s::x, float4},
      {"status y", "status_raw", "last_target.trans.y", s::y, float4},
      {"status z", "status_raw", "last_target.trans.z", s::z, float4},
      {"status ez", "status_raw", "status_ez", s::ez, float4},
      {"status ey", "status_raw", "status_ey", s::ey, float4},
      {"status ex", "status_raw", "status_ex", s::ex, float4},
      {"status flags", "status_raw", "status_flags", s::flags, udint},
      {"status clock", "status_raw", "status_clock_ms", s::clock_ms, udint},
      {"path magic", "path_raw", "PATH_MAGIC", t::magic, udint},
      {"path seq", "path_raw", "status_seq", t::seq, udint},
      {"path x", "path_raw", "planned.trans.x", t::x, float4},
      {"path y", "path_raw", "planned.trans.y", t::y, float4},
      {"path z", "path_raw", "planned.trans.z", t::z, float4},
      {"path ez", "path_raw", "path_ez", t::ez, float4},
      {"path ey", "path_raw", "path_ey", t::ey, float4},
      {"path ex", "path_raw", "path_ex", t::ex, float4},
      {"path flags", "path_raw", "PATH_FLAGS", t::flags, udint},
      {"path clock", "path_raw", "path_clock_ms", t::clock_ms, udint},
  };
  return e;
}

std::vector<std::string> check_consistency(std::string_view module_source,
                                           const ProtocolExpectations& expected) {
  Module m;
  rapid_world::add_world(m.engine);
  std::vector<std::string> problems;
  for (const r::Diagnostic& d : m.engine.load(module_source, "ContourServer.mod")) {
    problems.push_back(d.str());
  }
  if (!problems.empty()) return problems;  // the engine's check comes first
  const r::LexResult lex = r::tokenize(module_source, "ContourServer.mod");
  m.tree = r::parse(lex.tokens, "ContourServer.mod").module;
  check_constants(m, expected.constants, problems);
  check_accesses(m, "unpackrawbytes", false, expected.unpacks, problems);
  check_accesses(m, "packrawbytes", true, expected.packs, problems);
  check_receive(m, expected, problems);
  return problems;
}

}  // namespace contourd::rapid_check
