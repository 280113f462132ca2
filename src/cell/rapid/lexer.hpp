#pragma once
// RAPID's lexical level (kernel manual, "Lexical elements"): identifiers and reserved words
// (case-insensitive, at most 32 characters), num literals (decimal, exponent, 0x / 0o / 0b
// integers), string literals ("" for a quote, \\ for a backslash, \hh for a character code; at
// most 80 characters), `!` comments and the delimiters. Positions are 1-based line and column
// (a tab counts as one column).
#include <string>
#include <string_view>
#include <vector>

#include "contourd/cell/rapid/engine.hpp"

namespace contourd::cell::rapid {

struct Pos {
  int line = 0;
  int column = 0;
};

enum class TokenKind : std::uint8_t { identifier, number, string, symbol, end };

struct Token {
  TokenKind kind = TokenKind::end;
  std::string text;       ///< as written (identifier, symbol, literal source)
  std::string lower;      ///< identifier in lower case (RAPID names are case-insensitive)
  std::string value;      ///< string literal, decoded
  double number = 0.0;    ///< num literal as a binary64 (its value as a dnum)
  float number_f = 0.0f;  ///< the same literal rounded once to binary32 (its value as a num)
  Pos pos;
  bool broken = false;  ///< the lexer reported an error in it (the parser adds none there)
};

struct LexResult {
  std::vector<Token> tokens;  ///< ends with one TokenKind::end
  std::vector<Diagnostic> diagnostics;
};

LexResult tokenize(std::string_view source, const std::string& file);

/// RAPID's reserved words (kernel manual, "Reserved words"), lower case.
bool is_reserved_word(std::string_view lower);

inline constexpr std::size_t max_identifier_length = 32;

}  // namespace contourd::cell::rapid
