#pragma once
// Numbers and values as RAPID writes them: ValToStr (num with 6 significant digits, dnum with
// 15, records as aggregates "[1,2,3]", strings quoted, TRUE / FALSE) and NumToStr (a fixed
// number of decimals, or a mantissa with them and a two-digit exponent with \Exp).
#include <string>

#include "contourd/cell/rapid/value.hpp"

namespace contourd::cell::rapid {

std::string format_num(float v);
std::string format_dnum(double v);
/// ValToStr; may be longer than 80 characters (the caller raises ERR_STRTOOLONG).
std::string format_value(const Value& v);
/// NumToStr(v, decimals [\Exp]); decimals 0 ... 15 (the caller checks).
std::string format_fixed(double v, int decimals, bool exponent);

}  // namespace contourd::cell::rapid
