#pragma once
// The gains in use and the outcome of the last reload, for the page. Written by the signal thread
// (which does the reloads, SIGHUP or the page's action) and read by the HMI thread; never touched
// by the cycle, so a mutex is fine here.
#include <cstdint>
#include <mutex>
#include <string>

#include "contourd/control/params.hpp"

namespace contourd::hmi {

enum class ReloadStatus : std::uint8_t { none, accepted, refused };
const char* to_string(ReloadStatus s);

struct SettingsView {
  control::AxisGains gains;
  ReloadStatus reload = ReloadStatus::none;
  std::string reload_at_utc;   ///< "2026-12-21 05:01:02 UTC"; "" before the first reload
  std::string reload_message;  ///< what was applied, or the errors that refused it
  std::uint64_t version = 0;   ///< counts every change
};

class SettingsBoard {
 public:
  explicit SettingsBoard(const control::AxisGains& gains);
  void reload_accepted(const control::AxisGains& gains, std::string message);
  void reload_refused(std::string message);
  SettingsView view() const;

 private:
  void reloaded(ReloadStatus status, std::string message);

  mutable std::mutex mutex_;
  SettingsView view_;
};

}  // namespace contourd::hmi
