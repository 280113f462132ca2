// The hand codec of EGM's subset (egm.hpp). Decoding works on drafts that record which required
// fields were seen, so that occurrences merge as protobuf merges them and the required fields
// are judged on the merged message, then turns the drafts into the public types.
#include <bit>
#include <cmath>
#include <cstring>

#include "contourd/protocol/egm.hpp"

namespace contourd::protocol::egm {
namespace {

// Wire types.
constexpr std::uint32_t varint = 0, fixed64 = 1, length_delimited = 2, start_group = 3,
                        end_group = 4, fixed32 = 5;
constexpr int max_depth = 100;  // libprotobuf's default recursion limit

struct Reader {
  std::span<const std::byte> bytes;
  std::size_t at = 0;

  bool done() const { return at == bytes.size(); }

  DecodeError read_varint(std::uint64_t& v) {
    v = 0;
    for (int shift = 0; shift < 70; shift += 7) {
      if (at == bytes.size()) return DecodeError::truncated;
      const auto b = static_cast<std::uint8_t>(bytes[at++]);
      if (shift < 64) v |= static_cast<std::uint64_t>(b & 0x7Fu) << shift;
      if ((b & 0x80u) == 0) return DecodeError::none;
    }
    return DecodeError::malformed;  // more than 10 bytes
  }

  DecodeError read_fixed64(std::uint64_t& v) {
    if (bytes.size() - at < 8) return DecodeError::truncated;
    v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(bytes[at + i]) << (8 * i);
    at += 8;
    return DecodeError::none;
  }

  /// A length as libprotobuf 3.21 reads it (ReadSize): at most 5 bytes, the fifth below 8 (a
  /// size below 2 GiB), and no more than INT_MAX less its 16 slop bytes; anything else is
  /// malformed, however little it encodes (an over-long 0 included).
  DecodeError read_size(std::uint64_t& n) {
    constexpr std::uint64_t max_size = 0x7FFFFFFFu - 16u;
    n = 0;
    for (int i = 0; i < 5; ++i) {
      if (at == bytes.size()) return DecodeError::truncated;
      const auto b = static_cast<std::uint8_t>(bytes[at++]);
      if (i == 4 && b >= 8) return DecodeError::malformed;
      n |= static_cast<std::uint64_t>(b & 0x7Fu) << (7 * i);
      if ((b & 0x80u) == 0) return n > max_size ? DecodeError::malformed : DecodeError::none;
    }
    return DecodeError::malformed;  // not reached: a fifth byte below 8 ends the size
  }

  DecodeError read_length(std::span<const std::byte>& inner) {
    std::uint64_t n = 0;
    if (const auto e = read_size(n); e != DecodeError::none) return e;
    if (n > bytes.size() - at) return DecodeError::truncated;
    inner = bytes.subspan(at, static_cast<std::size_t>(n));
    at += static_cast<std::size_t>(n);
    return DecodeError::none;
  }

  /// The next tag. As libprotobuf reads it: at most 5 bytes, the value taken modulo 2^32; field
  /// 0 and wire types 6, 7 are errors.
  DecodeError read_tag(std::uint32_t& field, std::uint32_t& wire) {
    std::uint32_t tag = 0;
    for (int i = 0;; ++i) {
      if (i == 5) return DecodeError::malformed;
      if (at == bytes.size()) return DecodeError::truncated;
      const auto b = static_cast<std::uint8_t>(bytes[at++]);
      tag |= static_cast<std::uint32_t>(b & 0x7Fu) << (7 * i);  // bits past 32 fall off
      if ((b & 0x80u) == 0) break;
    }
    field = tag >> 3;
    wire = tag & 7u;
    if (field == 0 || wire > fixed32) return DecodeError::malformed;
    return DecodeError::none;
  }

  /// Skips one field's value of the given wire type (groups up to their matching end).
  DecodeError skip(std::uint32_t field, std::uint32_t wire, int depth) {
    std::uint64_t ignored = 0;
    std::span<const std::byte> inner;
    switch (wire) {
      case varint:
        return read_varint(ignored);
      case fixed64:
        return read_fixed64(ignored);
      case length_delimited:
        return read_length(inner);
      case fixed32:
        if (bytes.size() - at < 4) return DecodeError::truncated;
        at += 4;
        return DecodeError::none;
      case start_group: {
        if (depth + 1 > max_depth) return DecodeError::too_deep;
        while (true) {
          std::uint32_t f = 0, w = 0;
          if (const auto e = read_tag(f, w); e != DecodeError::none) return e;
          if (w == end_group) return f == field ? DecodeError::none : DecodeError::malformed;
          if (const auto e = skip(f, w, depth + 1); e != DecodeError::none) return e;
        }
      }
      default:  // an end of group with no start
        return DecodeError::malformed;
    }
  }
};

double as_double(std::uint64_t bits) { return std::bit_cast<double>(bits); }

// ---- drafts ------------------------------------------------------------------------------------

template <int N>
struct Doubles {  // a message of N required doubles, fields 1..N
  double v[N] = {};
  std::uint8_t seen = 0;
  bool complete() const { return seen == (1u << N) - 1; }
};

struct PoseDraft {
  bool has_pos = false, has_orient = false, has_euler = false;
  Doubles<3> pos;
  Doubles<4> orient;
  Doubles<3> euler;
};

struct ClockDraft {
  std::uint64_t v[2] = {};
  std::uint8_t seen = 0;
};

struct EnumDraft {  // a message whose one field (1) is a required closed enum
  std::optional<std::uint32_t> state;
};

struct HeaderDraft {
  std::optional<std::uint32_t> seqno, tm;
  std::optional<MessageType> mtype;
};

struct Part {  // feedBack or planned: only cartesian and time are kept
  bool has_cartesian = false, has_time = false;
  PoseDraft cartesian;
  ClockDraft time;
};

struct RobotDraft {
  bool has_header = false, has_feedback = false, has_planned = false;
  HeaderDraft header;
  Part feedback, planned;
  std::optional<EnumDraft> motor, mci, rapid;
  std::optional<bool> convergence;
};

struct Failure {
  DecodeError error = DecodeError::none;
  const char* field = "";
};

// Each parser reads one (occurrence of a) message into its draft.

template <int N>
DecodeError parse_doubles(std::span<const std::byte> b, Doubles<N>& d, int depth) {
  Reader r{b};
  while (!r.done()) {
    std::uint32_t f = 0, w = 0;
    if (const auto e = r.read_tag(f, w); e != DecodeError::none) return e;
    if (f >= 1 && f <= N && w == fixed64) {
      std::uint64_t bits = 0;
      if (const auto e = r.read_fixed64(bits); e != DecodeError::none) return e;
      d.v[f - 1] = as_double(bits);
      d.seen |= static_cast<std::uint8_t>(1u << (f - 1));
    } else if (const auto e = r.skip(f, w, depth); e != DecodeError::none) {
      return e;
    }
  }
  return DecodeError::none;
}

/// A message of repeated doubles (EgmJoints and the like): parsed for validity, not kept.
DecodeError parse_repeated_doubles(std::span<const std::byte> b, int depth) {
  Reader r{b};
  while (!r.done()) {
    std::uint32_t f = 0, w = 0;
    if (const auto e = r.read_tag(f, w); e != DecodeError::none) return e;
    if (f == 1 && w == length_delimited) {  // packed
      std::span<const std::byte> packed;
      if (const auto e = r.read_length(packed); e != DecodeError::none) return e;
      if (packed.size() % 8 != 0) return DecodeError::malformed;
    } else if (const auto e = r.skip(f, w, depth); e != DecodeError::none) {
      return e;
    }
  }
  return DecodeError::none;
}

/// Reads a length-delimited sub-message with `parse`, one level deeper.
template <class Parse>
DecodeError sub_message(Reader& r, int depth, Parse parse) {
  if (depth + 1 > max_depth) return DecodeError::too_deep;
  std::span<const std::byte> inner;
  if (const auto e = r.read_length(inner); e != DecodeError::none) return e;
  return parse(inner, depth + 1);
}

DecodeError parse_clock(std::span<const std::byte> b, ClockDraft& c, int depth) {
  Reader r{b};
  while (!r.done()) {
    std::uint32_t f = 0, w = 0;
    if (const auto e = r.read_tag(f, w); e != DecodeError::none) return e;
    if ((f == 1 || f == 2) && w == varint) {
      if (const auto e = r.read_varint(c.v[f - 1]); e != DecodeError::none) return e;
      c.seen |= static_cast<std::uint8_t>(1u << (f - 1));
    } else if (const auto e = r.skip(f, w, depth); e != DecodeError::none) {
      return e;
    }
  }
  return DecodeError::none;
}

DecodeError parse_pose(std::span<const std::byte> b, PoseDraft& p, int depth) {
  Reader r{b};
  while (!r.done()) {
    std::uint32_t f = 0, w = 0;
    if (const auto e = r.read_tag(f, w); e != DecodeError::none) return e;
    DecodeError e = DecodeError::none;
    if (f == 1 && w == length_delimited) {
      p.has_pos = true;
      e = sub_message(r, depth, [&](auto in, int d) { return parse_doubles(in, p.pos, d); });
    } else if (f == 2 && w == length_delimited) {
      p.has_orient = true;
      e = sub_message(r, depth, [&](auto in, int d) { return parse_doubles(in, p.orient, d); });
    } else if (f == 3 && w == length_delimited) {
      p.has_euler = true;
      e = sub_message(r, depth, [&](auto in, int d) { return parse_doubles(in, p.euler, d); });
    } else {
      e = r.skip(f, w, depth);
    }
    if (e != DecodeError::none) return e;
  }
  return DecodeError::none;
}

/// EgmFeedBack and EgmPlanned share their layout: joints 1, cartesian 2, externalJoints 3,
/// time 4.
DecodeError parse_part(std::span<const std::byte> b, Part& p, int depth) {
  Reader r{b};
  while (!r.done()) {
    std::uint32_t f = 0, w = 0;
    if (const auto e = r.read_tag(f, w); e != DecodeError::none) return e;
    DecodeError e = DecodeError::none;
    if ((f == 1 || f == 3) && w == length_delimited) {
      e = sub_message(r, depth, [](auto in, int d) { return parse_repeated_doubles(in, d); });
    } else if (f == 2 && w == length_delimited) {
      p.has_cartesian = true;
      e = sub_message(r, depth, [&](auto in, int d) { return parse_pose(in, p.cartesian, d); });
    } else if (f == 4 && w == length_delimited) {
      p.has_time = true;
      e = sub_message(r, depth, [&](auto in, int d) { return parse_clock(in, p.time, d); });
    } else {
      e = r.skip(f, w, depth);
    }
    if (e != DecodeError::none) return e;
  }
  return DecodeError::none;
}

/// A message whose field 1 is an enum with values 0..max_value (closed: others leave it unset).
DecodeError parse_enum(std::span<const std::byte> b, EnumDraft& s, std::uint32_t max_value,
                       int depth) {
  Reader r{b};
  while (!r.done()) {
    std::uint32_t f = 0, w = 0;
    if (const auto e = r.read_tag(f, w); e != DecodeError::none) return e;
    if (f == 1 && w == varint) {
      std::uint64_t v = 0;
      if (const auto e = r.read_varint(v); e != DecodeError::none) return e;
      // An enum is an int32 on the wire: its value is the low 32 bits, read as signed.
      const auto value = static_cast<std::int32_t>(static_cast<std::uint32_t>(v));
      if (value >= 0 && static_cast<std::uint32_t>(value) <= max_value) {
        s.state = static_cast<std::uint32_t>(value);
      }
    } else if (const auto e = r.skip(f, w, depth); e != DecodeError::none) {
      return e;
    }
  }
  return DecodeError::none;
}

DecodeError parse_header(std::span<const std::byte> b, HeaderDraft& h, int depth) {
  Reader r{b};
  while (!r.done()) {
    std::uint32_t f = 0, w = 0;
    if (const auto e = r.read_tag(f, w); e != DecodeError::none) return e;
    if (f >= 1 && f <= 3 && w == varint) {
      std::uint64_t v = 0;
      if (const auto e = r.read_varint(v); e != DecodeError::none) return e;
      const auto low = static_cast<std::uint32_t>(v);
      if (f == 1) {
        h.seqno = low;
      } else if (f == 2) {
        h.tm = low;
      } else if (static_cast<std::int32_t>(low) >= 0 && low <= 4) {
        h.mtype = static_cast<MessageType>(low);
      }
    } else if (const auto e = r.skip(f, w, depth); e != DecodeError::none) {
      return e;
    }
  }
  return DecodeError::none;
}

DecodeError parse_robot(std::span<const std::byte> b, RobotDraft& m) {
  Reader r{b};
  constexpr int depth = 0;
  while (!r.done()) {
    std::uint32_t f = 0, w = 0;
    if (const auto e = r.read_tag(f, w); e != DecodeError::none) return e;
    DecodeError e = DecodeError::none;
    auto enum_field = [&](std::optional<EnumDraft>& s, std::uint32_t max_value) {
      if (!s) s.emplace();
      return sub_message(r, depth,
                         [&](auto in, int d) { return parse_enum(in, *s, max_value, d); });
    };
    if (w == length_delimited && f == 1) {
      m.has_header = true;
      e = sub_message(r, depth, [&](auto in, int d) { return parse_header(in, m.header, d); });
    } else if (w == length_delimited && f == 2) {
      m.has_feedback = true;
      e = sub_message(r, depth, [&](auto in, int d) { return parse_part(in, m.feedback, d); });
    } else if (w == length_delimited && f == 3) {
      m.has_planned = true;
      e = sub_message(r, depth, [&](auto in, int d) { return parse_part(in, m.planned, d); });
    } else if (w == length_delimited && f == 4) {
      e = enum_field(m.motor, 2);
    } else if (w == length_delimited && f == 5) {
      e = enum_field(m.mci, 3);
    } else if (w == varint && f == 6) {
      std::uint64_t v = 0;
      e = r.read_varint(v);
      m.convergence = v != 0;
    } else if (w == length_delimited && (f == 7 || f == 9)) {  // testSignals, measuredForce
      e = sub_message(r, depth, [](auto in, int d) { return parse_repeated_doubles(in, d); });
    } else if (w == length_delimited && f == 8) {
      e = enum_field(m.rapid, 2);
    } else {
      e = r.skip(f, w, depth);
    }
    if (e != DecodeError::none) return e;
  }
  return DecodeError::none;
}

// ---- drafts to the public types ----------------------------------------------------------------

bool finite(std::span<const double> values) {
  for (const double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

/// The draft's pose, or the first required field missing or value not finite.
Failure finish_pose(const PoseDraft& d, Pose& out, const char* const names[3]) {
  if (d.has_pos) {
    if (!d.pos.complete()) return {DecodeError::missing_required, names[0]};
    if (!finite(d.pos.v)) return {DecodeError::non_finite, names[0]};
    out.pos = Cartesian{d.pos.v[0], d.pos.v[1], d.pos.v[2]};
  }
  if (d.has_orient) {
    if (!d.orient.complete()) return {DecodeError::missing_required, names[1]};
    if (!finite(d.orient.v)) return {DecodeError::non_finite, names[1]};
    out.orient = Quaternion{d.orient.v[0], d.orient.v[1], d.orient.v[2], d.orient.v[3]};
  }
  if (d.has_euler) {
    if (!d.euler.complete()) return {DecodeError::missing_required, names[2]};
    if (!finite(d.euler.v)) return {DecodeError::non_finite, names[2]};
    out.euler = Euler{d.euler.v[0], d.euler.v[1], d.euler.v[2]};
  }
  return {};
}

constexpr const char* feedback_names[3] = {"feedBack.cartesian.pos", "feedBack.cartesian.orient",
                                           "feedBack.cartesian.euler"};
constexpr const char* planned_names[3] = {"planned.cartesian.pos", "planned.cartesian.orient",
                                          "planned.cartesian.euler"};

Failure finish(const RobotDraft& d, RobotMessage& m) {
  if (d.has_header) m.header = Header{d.header.seqno, d.header.tm, d.header.mtype};
  // Required fields first, in every part, as protobuf's IsInitialized looks at all of them.
  if (d.has_feedback && d.feedback.has_time && d.feedback.time.seen != 3) {
    return {DecodeError::missing_required, "feedBack.time"};
  }
  if (d.has_planned && d.planned.has_time && d.planned.time.seen != 3) {
    return {DecodeError::missing_required, "planned.time"};
  }
  if (d.motor && !d.motor->state) return {DecodeError::missing_required, "motorState.state"};
  if (d.mci && !d.mci->state) return {DecodeError::missing_required, "mciState.state"};
  if (d.rapid && !d.rapid->state) return {DecodeError::missing_required, "rapidExecState.state"};
  const PoseDraft empty;
  for (const auto* p : {&d.feedback, &d.planned}) {
    const bool present = (p == &d.feedback ? d.has_feedback : d.has_planned) && p->has_cartesian;
    const auto& c = present ? p->cartesian : empty;
    const char* const* names = p == &d.feedback ? feedback_names : planned_names;
    if ((c.has_pos && !c.pos.complete()) || (c.has_orient && !c.orient.complete()) ||
        (c.has_euler && !c.euler.complete())) {
      Pose ignored;
      return finish_pose(c, ignored, names);
    }
  }
  if (d.has_feedback && d.feedback.has_cartesian) {
    Pose p;
    if (const auto f = finish_pose(d.feedback.cartesian, p, feedback_names);
        f.error != DecodeError::none) {
      return f;
    }
    m.feedback = p;
  }
  if (d.has_feedback && d.feedback.has_time) {
    m.feedback_time = Clock{d.feedback.time.v[0], d.feedback.time.v[1]};
  }
  if (d.has_planned && d.planned.has_cartesian) {
    Pose p;
    if (const auto f = finish_pose(d.planned.cartesian, p, planned_names);
        f.error != DecodeError::none) {
      return f;
    }
    m.planned = p;
  }
  if (d.motor) m.motor_state = static_cast<MotorState>(*d.motor->state);
  if (d.mci) m.mci_state = static_cast<MciState>(*d.mci->state);
  if (d.rapid) m.rapid_exec_state = static_cast<RapidExecState>(*d.rapid->state);
  m.mci_convergence_met = d.convergence;
  return {};
}

// ---- encoding ----------------------------------------------------------------------------------

struct Writer {
  std::span<std::byte> out;
  std::size_t at = 0;
  bool overflow = false;

  void byte(std::uint8_t b) {
    if (at == out.size()) {
      overflow = true;
      return;
    }
    out[at++] = static_cast<std::byte>(b);
  }
  void varint_value(std::uint64_t v) {
    while (v >= 0x80u) {
      byte(static_cast<std::uint8_t>(v | 0x80u));
      v >>= 7;
    }
    byte(static_cast<std::uint8_t>(v));
  }
  void tag(std::uint32_t field, std::uint32_t wire) { varint_value((field << 3) | wire); }
  void double_field(std::uint32_t field, double v) {
    tag(field, fixed64);
    const auto bits = std::bit_cast<std::uint64_t>(v);
    for (int i = 0; i < 8; ++i) byte(static_cast<std::uint8_t>(bits >> (8 * i)));
  }
  void length(std::uint32_t field, std::size_t n) {
    tag(field, length_delimited);
    varint_value(n);
  }
};

std::size_t varint_size(std::uint64_t v) {
  std::size_t n = 1;
  while (v >= 0x80u) {
    v >>= 7;
    ++n;
  }
  return n;
}

}  // namespace

const char* to_string(DecodeError e) {
  switch (e) {
    case DecodeError::none:
      return "no error";
    case DecodeError::truncated:
      return "truncated (a field runs past the end of the datagram)";
    case DecodeError::malformed:
      return "not protobuf (bad varint, field number 0, wire type 6 or 7, or a stray end of "
             "group)";
    case DecodeError::too_deep:
      return "nested deeper than 100 messages or groups";
    case DecodeError::missing_required:
      return "a required field is missing";
    case DecodeError::non_finite:
      return "a pose value is NaN or infinite";
  }
  return "unknown decode error";
}

RobotDecode decode_robot(std::span<const std::byte> bytes) {
  RobotDraft draft;
  if (const auto e = parse_robot(bytes, draft); e != DecodeError::none) return {{}, e, ""};
  RobotMessage m;
  if (const auto f = finish(draft, m); f.error != DecodeError::none) {
    return {{}, f.error, f.field};
  }
  return {m, DecodeError::none, ""};
}

std::size_t encode_sensor(const SensorMessage& m, std::span<std::byte> out) {
  constexpr std::size_t pos_size = 3 * 9, orient_size = 4 * 9;
  constexpr std::size_t pose_size = 2 + pos_size + 2 + orient_size;
  constexpr std::size_t planned_size = 2 + pose_size;
  const std::size_t header_size = 1 + varint_size(m.seqno) + 1 + varint_size(m.tm_ms) + 2;
  Writer w{out};
  w.length(1, header_size);
  w.tag(1, varint);
  w.varint_value(m.seqno);
  w.tag(2, varint);
  w.varint_value(m.tm_ms);
  w.tag(3, varint);
  w.varint_value(static_cast<std::uint32_t>(MessageType::correction));
  w.length(2, planned_size);
  w.length(2, pose_size);
  w.length(1, pos_size);
  w.double_field(1, m.pos.x);
  w.double_field(2, m.pos.y);
  w.double_field(3, m.pos.z);
  w.length(2, orient_size);
  w.double_field(1, m.orient.u0);
  w.double_field(2, m.orient.u1);
  w.double_field(3, m.orient.u2);
  w.double_field(4, m.orient.u3);
  return w.overflow ? 0 : w.at;
}

}  // namespace contourd::protocol::egm
