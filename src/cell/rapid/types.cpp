#include "types.hpp"

#include <cctype>

namespace contourd::cell::rapid {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

int Type::component(std::string_view n) const {
  for (std::size_t i = 0; i < components.size(); ++i) {
    if (iequals(components[i].name, n)) return static_cast<int>(i);
  }
  return -1;
}

bool same_type(const Type* a, const Type* b) {
  if (a == nullptr || b == nullptr) return false;
  return &a->base() == &b->base();
}

const Type* TypeTable::add(std::string name, TypeKind kind, std::vector<Component> components,
                           const Type* alias_of) {
  auto t = std::make_unique<Type>();
  t->name = std::move(name);
  t->kind = kind;
  t->components = std::move(components);
  t->alias_of = alias_of;
  types_.push_back(std::move(t));
  return types_.back().get();
}

TypeTable::TypeTable() {
  // Atomic types and the aliases of num.
  num_ = add("num", TypeKind::num);
  dnum_ = add("dnum", TypeKind::dnum);
  bool_ = add("bool", TypeKind::boolean);
  string_ = add("string", TypeKind::string);
  errnum_ = add("errnum", TypeKind::num, {}, num_);
  add("inttypes", TypeKind::num, {}, num_);
  add("byte", TypeKind::num, {}, num_);
  add("dionum", TypeKind::num, {}, num_);
  // Externally Guided Motion's symbolic values (EGM_STATE_..., EGM_FRAME_..., EGM_STOP_...).
  add("egmstate", TypeKind::num, {}, num_);
  add("egmframetype", TypeKind::num, {}, num_);
  add("egmstopmode", TypeKind::num, {}, num_);
  // Non-value types.
  add("rawbytes", TypeKind::rawbytes);
  add("clock", TypeKind::clock);
  intnum_ = add("intnum", TypeKind::handle);
  for (const char* h : {"socketdev", "signaldi", "signaldo", "signalgi", "signalgo", "signalai",
                        "signalao", "egmident", "mecunit"}) {
    add(h, TypeKind::handle);
  }
  // The predefined records (RAPID reference manual, data types), components in order.
  const Type* n = num_;
  pos_ = add("pos", TypeKind::record, {{"x", n}, {"y", n}, {"z", n}});
  orient_ = add("orient", TypeKind::record, {{"q1", n}, {"q2", n}, {"q3", n}, {"q4", n}});
  pose_ = add("pose", TypeKind::record, {{"trans", pos_}, {"rot", orient_}});
  const Type* conf =
      add("confdata", TypeKind::record, {{"cf1", n}, {"cf4", n}, {"cf6", n}, {"cfx", n}});
  const Type* extjoint =
      add("extjoint", TypeKind::record,
          {{"eax_a", n}, {"eax_b", n}, {"eax_c", n}, {"eax_d", n}, {"eax_e", n}, {"eax_f", n}});
  robtarget_ = add("robtarget", TypeKind::record,
                   {{"trans", pos_}, {"rot", orient_}, {"robconf", conf}, {"extax", extjoint}});
  const Type* robjoint =
      add("robjoint", TypeKind::record,
          {{"rax_1", n}, {"rax_2", n}, {"rax_3", n}, {"rax_4", n}, {"rax_5", n}, {"rax_6", n}});
  add("jointtarget", TypeKind::record, {{"robax", robjoint}, {"extax", extjoint}});
  const Type* loaddata =
      add("loaddata", TypeKind::record,
          {{"mass", n}, {"cog", pos_}, {"aom", orient_}, {"ix", n}, {"iy", n}, {"iz", n}});
  add("tooldata", TypeKind::record, {{"robhold", bool_}, {"tframe", pose_}, {"tload", loaddata}});
  add("wobjdata", TypeKind::record,
      {{"robhold", bool_},
       {"ufprog", bool_},
       {"ufmec", string_},
       {"uframe", pose_},
       {"oframe", pose_}});
  add("egm_minmax", TypeKind::record, {{"min", n}, {"max", n}});
  add("speeddata", TypeKind::record, {{"v_tcp", n}, {"v_ori", n}, {"v_leax", n}, {"v_reax", n}});
  add("zonedata", TypeKind::record,
      {{"finep", bool_},
       {"pzone_tcp", n},
       {"pzone_ori", n},
       {"pzone_eax", n},
       {"zone_ori", n},
       {"zone_leax", n},
       {"zone_reax", n}});
}

const Type* TypeTable::find(std::string_view name) const {
  for (const auto& t : types_) {
    if (iequals(t->name, name)) return t.get();
  }
  return nullptr;
}

Value TypeTable::default_value(const Type& type, const std::vector<int>& dims) const {
  if (!dims.empty()) {
    Array a;
    const std::vector<int> inner(dims.begin() + 1, dims.end());
    a.elements.reserve(static_cast<std::size_t>(dims.front()));
    for (int i = 0; i < dims.front(); ++i) a.elements.push_back(default_value(type, inner));
    return Value(type.name, std::move(a));
  }
  switch (type.kind) {
    case TypeKind::num:
      return Value(type.name, 0.0f);
    case TypeKind::dnum:
      return Value(type.name, 0.0);
    case TypeKind::boolean:
      return Value(type.name, false);
    case TypeKind::string:
      return Value(type.name, std::string());
    case TypeKind::rawbytes:
      return Value(type.name, RawBytes{});
    case TypeKind::clock:
      return Value(type.name, ClockState{});
    case TypeKind::handle:
      return Value(type.name, Handle{});
    case TypeKind::record: {
      Record r;
      r.fields.reserve(type.components.size());
      for (const Component& c : type.components) {
        r.fields.emplace_back(c.name, default_value(*c.type));
      }
      return Value(type.name, std::move(r));
    }
  }
  return {};
}

std::string type_name(const Type* type, int dims) {
  std::string s = type ? type->name : "?";
  if (dims > 0) {
    s += "{*";
    for (int i = 1; i < dims; ++i) s += ",*";
    s += "}";
  }
  return s;
}

}  // namespace contourd::cell::rapid
