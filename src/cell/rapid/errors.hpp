#pragma once
// RAPID error numbers and the execution error the interpreter throws for them. ERRNO holds an
// errnum (an alias of num): 1..90 are the program's own (RAISE 5), the predefined ERR_ constants
// have the values errnum_of() gives (1001 upwards, in the order of ErrorCode).
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "contourd/cell/rapid/engine.hpp"

namespace contourd::cell::rapid {

inline constexpr int user_errnum_min = 1;
inline constexpr int user_errnum_max = 90;

/// Every ErrorCode, in declaration order.
const std::vector<ErrorCode>& all_error_codes();
int errnum_of(ErrorCode code);
std::optional<ErrorCode> error_code_of(int errnum);
/// "ERR_DIVZERO", or "error 5" for a program's own number.
std::string errnum_name(int errnum);

/// A recoverable execution error: the ERROR handler of the routine (or of its callers) takes it
/// with ERRNO = errnum.
class RapidError : public std::runtime_error {
 public:
  RapidError(int errnum, std::string detail)
      : std::runtime_error(detail), errnum_(errnum), detail_(std::move(detail)) {}
  RapidError(ErrorCode code, std::string detail) : RapidError(errnum_of(code), std::move(detail)) {}
  int errnum() const { return errnum_; }
  const std::string& detail() const { return detail_; }

 private:
  int errnum_;
  std::string detail_;
};

/// An execution error no ERROR handler may take (the controller's fatal errors): the program
/// stops where it is.
class FatalError : public std::runtime_error {
 public:
  explicit FatalError(std::string message) : std::runtime_error(std::move(message)) {}
};

}  // namespace contourd::cell::rapid
