// Fuzz target for config::load_string. Whatever the text, the result is a Config naming the file
// it was read as, or at least one error (never both: the result type holds one or the other). Every
// error says something, points inside the text, and is one printable line: no control characters (a
// quoted value must not carry an ANSI escape or a newline into the log), and valid UTF-8 whenever
// the text was. load_string must not throw, and must not fall back on its "internal error" net
// (that means some check let an exception escape from yaml-cpp or the key readers). A violation
// traps.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "contourd/config/loader.hpp"
#include "fuzz_target.hpp"

namespace {

/// Byte length of each line, without its '\n' (a text of n newlines has n + 1 lines).
std::vector<std::size_t> line_lengths(std::string_view text) {
  std::vector<std::size_t> lengths;
  std::size_t start = 0;
  for (std::size_t nl = text.find('\n'); nl != std::string_view::npos;
       nl = text.find('\n', start)) {
    lengths.push_back(nl - start);
    start = nl + 1;
  }
  lengths.push_back(text.size() - start);
  return lengths;
}

/// yaml-cpp counts columns in bytes only for UTF-8 input; text that it reads as UTF-16/32
/// (a NUL byte, or a UTF-16 byte-order mark) is re-encoded first, so only lines are checked.
bool read_as_utf8(std::string_view text) {
  if (text.find('\0') != std::string_view::npos) return false;
  return !(text.starts_with("\xFE\xFF") || text.starts_with("\xFF\xFE"));
}

/// Well-formed UTF-8 (no overlong forms, no surrogates, nothing above U+10FFFF).
bool valid_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b0 = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (b0 < 0x80) {
      ++i;
      continue;
    } else if (b0 >= 0xC2 && b0 <= 0xDF) {
      n = 1;
      cp = b0 & 0x1Fu;
    } else if (b0 >= 0xE0 && b0 <= 0xEF) {
      n = 2;
      cp = b0 & 0x0Fu;
    } else if (b0 >= 0xF0 && b0 <= 0xF4) {
      n = 3;
      cp = b0 & 0x07u;
    } else {
      return false;
    }
    if (s.size() - i <= n) return false;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b & 0xC0u) != 0x80u) return false;
      cp = cp << 6 | (b & 0x3Fu);
    }
    constexpr std::uint32_t smallest[4] = {0, 0x80, 0x800, 0x10000};
    if (cp < smallest[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n + 1;
  }
  return true;
}

bool has_control_character(std::string_view s) {
  for (const char c : s) {
    const auto b = static_cast<unsigned char>(c);
    if (b < 0x20 || b == 0x7F) return true;
  }
  return false;
}

using contourd::fuzz::property_violated;

void check_position(const contourd::config::ConfigError& e, std::string_view text,
                    const std::vector<std::size_t>& lines) {
  if (e.line == 0 && e.column == 0) return;  // position unknown
  // 1-based; one past the last character of a line (or of the text) is where EOF errors point.
  if (e.line <= 0 || static_cast<std::size_t>(e.line) > lines.size() || e.column <= 0) {
    property_violated("error position outside the text", e.str());
  }
  if (read_as_utf8(text) &&
      static_cast<std::size_t>(e.column) > lines[static_cast<std::size_t>(e.line) - 1] + 1) {
    property_violated("error column beyond the end of its line", e.str());
  }
}

void check_error(const contourd::config::ConfigError& e, std::string_view text,
                 const std::vector<std::size_t>& lines, bool text_is_utf8,
                 const std::string& name) {
  if (e.message.empty()) property_violated("error without a message", e.str());
  if (e.file != name) property_violated("error names another file", e.str());
  if (std::string_view(e.message).starts_with("internal error")) {
    property_violated("an exception escaped the loader's checks", e.str());
  }
  if (has_control_character(e.message) || has_control_character(e.key_path)) {
    property_violated("control character in an error message or key path", e.str());
  }
  if (text_is_utf8 && !(valid_utf8(e.message) && valid_utf8(e.key_path))) {
    property_violated("invalid UTF-8 in an error message for a UTF-8 text", e.str());
  }
  check_position(e, text, lines);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string name = "fuzz.yaml";
  const contourd::config::LoadResult result = contourd::config::load_string(text, name);

  if (result.ok()) {
    if (result.value().source_path != name) property_violated("Config names another file");
    return 0;
  }
  if (result.error().all.empty()) property_violated("rejected without an error");
  const std::vector<std::size_t> lines = line_lengths(text);
  const bool text_is_utf8 = valid_utf8(text);
  for (const contourd::config::ConfigError& e : result.error().all) {
    check_error(e, text, lines, text_is_utf8, name);
  }
  return 0;
}
