#include "errors.hpp"

namespace contourd::cell::rapid {
namespace {

constexpr int first_predefined_errnum = 1001;

}  // namespace

const char* to_string(ErrorCode e) {
  switch (e) {
    case ErrorCode::ERR_ALIASIO_DEF:
      return "ERR_ALIASIO_DEF";
    case ErrorCode::ERR_ALIASIO_TYPE:
      return "ERR_ALIASIO_TYPE";
    case ErrorCode::ERR_ARGVALERR:
      return "ERR_ARGVALERR";
    case ErrorCode::ERR_DIVZERO:
      return "ERR_DIVZERO";
    case ErrorCode::ERR_NUMOVERFLOW:
      return "ERR_NUMOVERFLOW";
    case ErrorCode::ERR_OVERFLOW:
      return "ERR_OVERFLOW";
    case ErrorCode::ERR_OUTOFBND:
      return "ERR_OUTOFBND";
    case ErrorCode::ERR_STRTOOLONG:
      return "ERR_STRTOOLONG";
    case ErrorCode::ERR_NOTINTVAL:
      return "ERR_NOTINTVAL";
    case ErrorCode::ERR_INT_NOTVAL:
      return "ERR_INT_NOTVAL";
    case ErrorCode::ERR_INT_MAXVAL:
      return "ERR_INT_MAXVAL";
    case ErrorCode::ERR_SOCK_CLOSED:
      return "ERR_SOCK_CLOSED";
    case ErrorCode::ERR_SOCK_TIMEOUT:
      return "ERR_SOCK_TIMEOUT";
    case ErrorCode::ERR_SOCK_ADDR_INVALID:
      return "ERR_SOCK_ADDR_INVALID";
    case ErrorCode::ERR_SOCK_STATE:
      return "ERR_SOCK_STATE";
    case ErrorCode::ERR_RCVDATA:
      return "ERR_RCVDATA";
    case ErrorCode::ERR_ALRDYCNT:
      return "ERR_ALRDYCNT";
    case ErrorCode::ERR_ARGNOTPER:
      return "ERR_ARGNOTPER";
    case ErrorCode::ERR_EXCRTYMAX:
      return "ERR_EXCRTYMAX";
    case ErrorCode::ERR_ILLRAISE:
      return "ERR_ILLRAISE";
    case ErrorCode::ERR_UNKINO:
      return "ERR_UNKINO";
    case ErrorCode::ERR_UDPUC_COMM:
      return "ERR_UDPUC_COMM";
  }
  return "ERR_?";
}

const std::vector<ErrorCode>& all_error_codes() {
  static const std::vector<ErrorCode> codes = [] {
    std::vector<ErrorCode> v;
    for (int i = 0; i <= static_cast<int>(ErrorCode::ERR_UDPUC_COMM); ++i) {
      v.push_back(static_cast<ErrorCode>(i));
    }
    return v;
  }();
  return codes;
}

int errnum_of(ErrorCode code) { return first_predefined_errnum + static_cast<int>(code); }

std::optional<ErrorCode> error_code_of(int errnum) {
  const int i = errnum - first_predefined_errnum;
  if (i < 0 || i > static_cast<int>(ErrorCode::ERR_UDPUC_COMM)) return std::nullopt;
  return static_cast<ErrorCode>(i);
}

std::string errnum_name(int errnum) {
  if (const auto code = error_code_of(errnum)) return to_string(*code);
  return "error " + std::to_string(errnum);
}

}  // namespace contourd::cell::rapid
