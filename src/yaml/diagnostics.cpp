#include "contourd/yaml/diagnostics.hpp"

#include <algorithm>
#include <cstddef>
#include <tuple>
#include <utility>

namespace contourd::yaml {
namespace {

constexpr std::size_t max_shown_chars = 40;

// Length of the well-formed UTF-8 sequence starting at s[i] (Unicode 15, table 3-7), 0 if none.
std::size_t utf8_sequence(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char lead = b(0);
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    n = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    n = 3;
    if (lead == 0xE0) lo = 0xA0;  // no overlong forms
    if (lead == 0xED) hi = 0x9F;  // no surrogates
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    n = 4;
    if (lead == 0xF0) lo = 0x90;
    if (lead == 0xF4) hi = 0x8F;  // nothing above U+10FFFF
  } else {
    return 0;
  }
  if (i + n > s.size() || b(1) < lo || b(1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (b(k) < 0x80 || b(k) > 0xBF) return 0;
  }
  return n;
}

}  // namespace

std::string shorten(std::string_view s) {
  if (s.size() <= max_shown_chars) return std::string(s);
  // Cut at a character boundary: never inside a UTF-8 sequence (continuation bytes 0x80-0xBF).
  std::size_t cut = max_shown_chars - 3;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  return std::string(s.substr(0, cut)) + "...";
}

std::string printable(std::string_view s) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    if (b >= 0x20 && b < 0x7F) {
      out += s[i++];
      continue;
    }
    if (b >= 0x80) {
      if (const std::size_t n = utf8_sequence(s, i)) {
        out.append(s.substr(i, n));
        i += n;
        continue;
      }
    }
    switch (s[i]) {
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        out += "\\x";
        out += hex[b >> 4];
        out += hex[b & 0xF];
    }
    ++i;
  }
  return out;
}

void Diagnostics::add(const YAML::Mark& at, std::string key_path, std::string message) {
  const Origin origin = origin_of(key_path);
  add_in(origin, at, std::move(key_path), std::move(message));
}

void Diagnostics::add_in(const Origin& origin, const YAML::Mark& at, std::string key_path,
                         std::string message) {
  Error e;
  e.file = origin.file;
  if (!at.is_null() && origin.has_positions) {
    e.line = at.line + 1;
    e.column = at.column + 1;
  }
  // Text from the file (keys, values, yaml-cpp's own messages) reaches the log: one line each,
  // no terminal control sequences.
  e.key_path = printable(key_path);
  e.message = printable(message);
  errors_.emplace_back(origin.layer, std::move(e));
}

void Diagnostics::add_found(int layer, std::vector<Error> errors) {
  for (Error& e : errors) errors_.emplace_back(layer, std::move(e));
}

namespace {

/// `path` is `key` or lies below it ("control.dz.P" below "control.dz", not below "control.d").
bool at_or_below(std::string_view path, std::string_view key) {
  if (key.empty()) return true;
  return path.starts_with(key) && (path.size() == key.size() || path[key.size()] == '.');
}

}  // namespace

void Diagnostics::set_origin(const std::string& key_path, Origin origin) {
  std::erase_if(origins_, [&](const auto& o) { return at_or_below(o.first, key_path); });
  origins_.emplace_back(key_path, std::move(origin));
}

const Origin& Diagnostics::origin_of(std::string_view key_path) const {
  const Origin* best = &base_;
  std::size_t best_length = 0;
  for (const auto& [key, origin] : origins_) {
    if (at_or_below(key_path, key) && (best == &base_ || key.size() > best_length)) {
      best = &origin;
      best_length = key.size();
    }
  }
  return *best;
}

std::vector<Error> Diagnostics::take_sorted() {
  std::stable_sort(errors_.begin(), errors_.end(), [](const auto& a, const auto& b) {
    return std::tuple(a.first, a.second.line, a.second.column) <
           std::tuple(b.first, b.second.line, b.second.column);
  });
  std::vector<Error> sorted;
  sorted.reserve(errors_.size());
  for (auto& [layer, error] : errors_) sorted.push_back(std::move(error));
  errors_.clear();
  return sorted;
}

}  // namespace contourd::yaml
