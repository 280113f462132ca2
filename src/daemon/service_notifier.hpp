#pragma once
// The daemon under systemd (Type=notify, WatchdogSec=): a thread of normal priority that watches
// the cycle's heartbeat (runtime::CycleProgress) and tells systemd
//   READY=1     once the cycle has run on a real sync (every device was opened before it started),
//   STATUS=...  the state and the latched fault, whenever they change, and a stall,
//   WATCHDOG=1  every tick in which the heartbeat advanced: a hung cycle stops the petting and
//               systemd kills and restarts the service after WatchdogSec,
//   STOPPING=1  at shutdown.
// The cycle itself makes no system call for this: it only stores atomics.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "contourd/runtime/cycle_progress.hpp"
#include "systemd_notify.hpp"

namespace contourd::daemon {

struct NotifierOptions {
  double period_s = 0.15;  ///< the cycle's period
  /// systemd's WatchdogSec (nullopt: none). Petted at a quarter of it, or slower when the cycle
  /// is so slow that a quarter would not always see a heartbeat (min_tick).
  std::optional<std::chrono::microseconds> watchdog;
  std::string waiting_for;  ///< what the first sync comes from, for STATUS ("the robot's status")
};

class ServiceNotifier {
 public:
  ServiceNotifier(NotifySocket socket, const runtime::CycleProgress& progress,
                  NotifierOptions options);
  ~ServiceNotifier();  ///< stop() if not done
  ServiceNotifier(const ServiceNotifier&) = delete;
  ServiceNotifier& operator=(const ServiceNotifier&) = delete;

  /// STOPPING=1 with a last STATUS, and the thread ends (no more WATCHDOG).
  void stop();

  /// How often the heartbeat is looked at (and the watchdog petted).
  std::chrono::microseconds tick() const { return tick_; }
  /// The shortest tick that always sees a heartbeat of a live cycle: three of its longest gaps
  /// (a period, or a 50 ms slice of a sync wait), so that a late cycle is no stall.
  static std::chrono::microseconds min_tick(double period_s);

  /// A warning when WatchdogSec is too short for the cycle (empty: none).
  const std::string& warning() const { return warning_; }

 private:
  void run();
  std::string status_text(bool stalled, double stalled_s) const;

  NotifySocket socket_;
  const runtime::CycleProgress& progress_;
  NotifierOptions options_;
  std::chrono::microseconds tick_{};
  std::string warning_;

  std::mutex mutex_;  // only for the stop request; never touched by the cycle
  std::condition_variable wake_;
  bool stop_requested_ = false;
  std::thread thread_;
};

}  // namespace contourd::daemon
