#include "contourd/hmi/settings_board.hpp"

#include <ctime>

namespace contourd::hmi {
namespace {

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

}  // namespace

const char* to_string(ReloadStatus s) {
  switch (s) {
    case ReloadStatus::none:
      return "none";
    case ReloadStatus::accepted:
      return "accepted";
    case ReloadStatus::refused:
      return "refused";
  }
  return "none";
}

SettingsBoard::SettingsBoard(const control::AxisGains& gains) { view_.gains = gains; }

void SettingsBoard::reload_accepted(const control::AxisGains& gains, std::string message) {
  const std::lock_guard<std::mutex> lock(mutex_);
  view_.gains = gains;
  reloaded(ReloadStatus::accepted, std::move(message));
}

void SettingsBoard::reload_refused(std::string message) {
  const std::lock_guard<std::mutex> lock(mutex_);
  reloaded(ReloadStatus::refused, std::move(message));
}

void SettingsBoard::reloaded(ReloadStatus status, std::string message) {
  view_.reload = status;
  view_.reload_at_utc = utc_now();
  view_.reload_message = std::move(message);
  ++view_.version;
}

SettingsView SettingsBoard::view() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return view_;
}

}  // namespace contourd::hmi
