#pragma once
// The data types the engine knows (no RECORD declarations: the predefined ones only): atomic num,
// dnum, bool and string; the alias types of num (errnum, inttypes, byte, dionum); the predefined
// records (pos, orient, pose, confdata, extjoint, robtarget, robjoint, jointtarget, loaddata,
// tooldata, wobjdata, speeddata, zonedata); and the non-value types only built-ins look into
// (rawbytes, clock) or the host numbers (socketdev, the signal types, intnum).
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "contourd/cell/rapid/value.hpp"

namespace contourd::cell::rapid {

enum class TypeKind : std::uint8_t { num, dnum, boolean, string, record, rawbytes, clock, handle };

struct Type;

struct Component {
  std::string name;
  const Type* type = nullptr;
};

struct Type {
  std::string name;  ///< as RAPID writes it
  TypeKind kind = TypeKind::num;
  const Type* alias_of = nullptr;     ///< errnum, inttypes, byte, dionum: num
  std::vector<Component> components;  ///< records, in order

  /// Value data: can be CONST or PERS, assigned, compared and given an initial value. rawbytes,
  /// clock and the handles are non-value data: VAR only, passed by reference.
  bool value_type() const {
    return kind != TypeKind::rawbytes && kind != TypeKind::clock && kind != TypeKind::handle;
  }
  bool numeric() const { return kind == TypeKind::num || kind == TypeKind::dnum; }
  /// The component `name` (case-insensitive), or -1.
  int component(std::string_view name) const;
  /// The type an alias stands for (itself otherwise).
  const Type& base() const { return alias_of ? *alias_of : *this; }
};

/// Equal types, an alias being equal to its base type.
bool same_type(const Type* a, const Type* b);

class TypeTable {
 public:
  TypeTable();
  TypeTable(const TypeTable&) = delete;
  TypeTable& operator=(const TypeTable&) = delete;

  /// A type by name, case-insensitive; nullptr if none.
  const Type* find(std::string_view name) const;

  const Type& num() const { return *num_; }
  const Type& dnum() const { return *dnum_; }
  const Type& boolean() const { return *bool_; }
  const Type& string() const { return *string_; }
  const Type& errnum() const { return *errnum_; }
  const Type& intnum() const { return *intnum_; }
  const Type& pos() const { return *pos_; }
  const Type& orient() const { return *orient_; }
  const Type& pose() const { return *pose_; }
  const Type& robtarget() const { return *robtarget_; }

  /// The value data of `type` starts with: 0, FALSE, "", records of those, handles -1, empty
  /// rawbytes, a stopped clock at 0; `dims` array sizes make an array of them.
  Value default_value(const Type& type, const std::vector<int>& dims = {}) const;

 private:
  const Type* add(std::string name, TypeKind kind, std::vector<Component> components = {},
                  const Type* alias_of = nullptr);
  std::vector<std::unique_ptr<Type>> types_;
  const Type* num_ = nullptr;
  const Type* dnum_ = nullptr;
  const Type* bool_ = nullptr;
  const Type* string_ = nullptr;
  const Type* errnum_ = nullptr;
  const Type* intnum_ = nullptr;
  const Type* pos_ = nullptr;
  const Type* orient_ = nullptr;
  const Type* pose_ = nullptr;
  const Type* robtarget_ = nullptr;
};

/// "num", "robtarget{*}", ... for messages.
std::string type_name(const Type* type, int dims);

/// Lower case (RAPID names are case-insensitive).
std::string lower(std::string_view s);
bool iequals(std::string_view a, std::string_view b);

}  // namespace contourd::cell::rapid
