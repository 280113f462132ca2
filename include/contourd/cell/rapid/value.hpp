#pragma once
// A RAPID value. `num` is an IEEE binary32 (every operation rounds to it), `dnum` a binary64,
// strings hold at most 80 characters; records are the predefined data types' components
// (pos, orient, pose, robtarget, tooldata, ...) by name and in order; arrays are 1-based. A few
// types are objects that only built-ins look into: rawbytes (up to 1024 bytes and a valid length),
// clock (a stop-watch), and handles the host numbers itself (socketdev, signaldo, intnum).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace contourd::cell::rapid {

inline constexpr std::size_t max_string_length = 80;
inline constexpr std::size_t rawbytes_capacity = 1024;

struct RawBytes {
  std::array<std::uint8_t, rawbytes_capacity> bytes{};
  std::size_t length = 0;  ///< valid bytes (RawBytesLen)
};

/// A stop-watch: ClkReset, ClkStart, ClkStop, ClkRead in the host's time.
struct ClockState {
  bool running = false;
  double started_s = 0.0;      ///< host time of the last ClkStart while running
  double accumulated_s = 0.0;  ///< time counted before the last ClkStart
};

/// socketdev, signaldo, intnum: what the host (or the engine, for intnum) attached; -1 = none.
struct Handle {
  int id = -1;
};

class Value;

struct Record {
  std::vector<std::pair<std::string, Value>> fields;  ///< component name, value; in order
};

struct Array {
  std::vector<Value> elements;  ///< element 1 is elements[0]
};

class Value {
 public:
  using Storage =
      std::variant<float, double, bool, std::string, Record, Array, RawBytes, ClockState, Handle>;

  Value() = default;
  Value(std::string type, Storage storage) : type_(std::move(type)), storage_(std::move(storage)) {}

  static Value num(float v) { return Value("num", v); }
  static Value dnum(double v) { return Value("dnum", v); }
  static Value boolean(bool v) { return Value("bool", v); }
  /// Longer than 80 characters is the caller's error (ERR_STRTOOLONG); not checked here.
  static Value string(std::string v) { return Value("string", std::move(v)); }

  /// The data type's name as RAPID writes it ("num", "robtarget", "socketdev", ...).
  const std::string& type() const { return type_; }
  const Storage& storage() const { return storage_; }
  Storage& storage() { return storage_; }

  float as_num() const { return std::get<float>(storage_); }
  double as_dnum() const { return std::get<double>(storage_); }
  bool as_bool() const { return std::get<bool>(storage_); }
  const std::string& as_string() const { return std::get<std::string>(storage_); }
  RawBytes& as_rawbytes() { return std::get<RawBytes>(storage_); }
  const RawBytes& as_rawbytes() const { return std::get<RawBytes>(storage_); }
  ClockState& as_clock() { return std::get<ClockState>(storage_); }
  Handle& as_handle() { return std::get<Handle>(storage_); }
  const Handle& as_handle() const { return std::get<Handle>(storage_); }

  /// A record's component by name (RAPID names are case-insensitive); nullptr if none.
  const Value* field(std::string_view name) const;
  Value* field(std::string_view name);
  /// Element `index` (1-based) of an array; nullptr out of bounds.
  const Value* element(std::size_t index) const;
  Value* element(std::size_t index);

 private:
  std::string type_;
  Storage storage_;
};

}  // namespace contourd::cell::rapid
