#include "contourd/cell/rapid/value.hpp"

#include "contourd/cell/rapid/engine.hpp"
#include "types.hpp"

namespace contourd::cell::rapid {

const Value* Value::field(std::string_view name) const {
  const auto* r = std::get_if<Record>(&storage_);
  if (r == nullptr) return nullptr;
  for (const auto& [n, v] : r->fields) {
    if (iequals(n, name)) return &v;
  }
  return nullptr;
}

Value* Value::field(std::string_view name) {
  return const_cast<Value*>(static_cast<const Value*>(this)->field(name));
}

const Value* Value::element(std::size_t index) const {
  const auto* a = std::get_if<Array>(&storage_);
  if (a == nullptr || index == 0 || index > a->elements.size()) return nullptr;
  return &a->elements[index - 1];
}

Value* Value::element(std::size_t index) {
  return const_cast<Value*>(static_cast<const Value*>(this)->element(index));
}

std::string Diagnostic::str() const {
  return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message;
}

}  // namespace contourd::cell::rapid
