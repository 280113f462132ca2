#pragma once
// Signal handling on a thread of its own (sigtimedwait on signals blocked everywhere else), so
// that the cycle sees only lock-free flags: SIGINT/SIGTERM stop, SIGHUP reloads the gains (reported
// on the HMI's settings board), SIGUSR1 requests a fault reset.
#include <atomic>
#include <string>
#include <thread>

#include "contourd/config/config.hpp"
#include "contourd/config/loader.hpp"
#include "contourd/hmi/settings_board.hpp"
#include "contourd/runtime/cycle.hpp"

namespace contourd::daemon {

/// Block the handled signals in the calling thread; call before starting any other thread.
void block_signals();

class SignalThread {
 public:
  /// Reloads are reported on `settings` (the page shows them).
  SignalThread(config::Sources sources, const config::Config& running, runtime::CycleInputs& inputs,
               runtime::TelemetryChannel& telemetry, hmi::SettingsBoard& settings);
  ~SignalThread();
  SignalThread(const SignalThread&) = delete;
  SignalThread& operator=(const SignalThread&) = delete;

 private:
  void run();
  void reload();

  config::Sources sources_;  ///< read again at each SIGHUP
  config::Config running_;
  runtime::CycleInputs& inputs_;
  runtime::TelemetryChannel& telemetry_;
  hmi::SettingsBoard& settings_;
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace contourd::daemon
