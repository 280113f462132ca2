#include "access.hpp"

namespace contourd::hmi {

bool token_matches(std::string_view given, std::string_view token) {
  if (token.empty()) return false;
  unsigned diff = given.size() == token.size() ? 0U : 1U;
  for (std::size_t i = 0; i < given.size(); ++i) {
    diff |=
        static_cast<unsigned char>(given[i]) ^ static_cast<unsigned char>(token[i % token.size()]);
  }
  return diff == 0;
}

bool same_origin(std::string_view origin, std::string_view host) {
  if (origin.empty()) return true;
  constexpr std::string_view scheme = "http://";
  return !host.empty() && origin.size() == scheme.size() + host.size() &&
         origin.substr(0, scheme.size()) == scheme && origin.substr(scheme.size()) == host;
}

bool RateLimit::allow(Clock::time_point now) {
  while (!times_.empty() && now - times_.front() >= window_) times_.pop_front();
  if (static_cast<int>(times_.size()) >= limit_) return false;
  times_.push_back(now);
  return true;
}

bool LogLimit::allow(Clock::time_point now) {
  if (logged_ && now - last_ < interval_) {
    ++held_;
    return false;
  }
  logged_ = true;
  last_ = now;
  held_at_allow_ = held_;
  held_ = 0;
  return true;
}

std::string LogLimit::suffix() {
  if (held_at_allow_ == 0) return "";
  std::string s = " (" + std::to_string(held_at_allow_) + " more like it since the last line)";
  held_at_allow_ = 0;
  return s;
}

}  // namespace contourd::hmi
