#include "service_notifier.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace contourd::daemon {
namespace {

using std::chrono::microseconds;

microseconds seconds_to_us(double s) { return microseconds(std::llround(s * 1e6)); }

double us_to_seconds(microseconds us) { return static_cast<double>(us.count()) * 1e-6; }

}  // namespace

microseconds ServiceNotifier::min_tick(double period_s) {
  constexpr double sync_wait_slice_s = 0.050;  // Cycle::wait_for_sync's stop check
  return seconds_to_us(3.0 * std::max(period_s, sync_wait_slice_s));
}

ServiceNotifier::ServiceNotifier(NotifySocket socket, const runtime::CycleProgress& progress,
                                 NotifierOptions options)
    : socket_(std::move(socket)), progress_(progress), options_(std::move(options)) {
  const microseconds slowest = min_tick(options_.period_s);
  if (options_.watchdog) {
    const microseconds w = *options_.watchdog;
    tick_ = std::max(w / 4, slowest);
    if (tick_ > w / 2) {
      // Petting at half the interval still keeps systemd content; a late cycle may then be
      // taken for a stall, and the warning says what to set instead.
      tick_ = w / 2;
      warning_ = fmt::format(
          "WatchdogSec={:g} s is short for a {:g} ms cycle: a late cycle may be taken for a hung "
          "one; set it to at least {:g} s",
          us_to_seconds(w), options_.period_s * 1e3, us_to_seconds(slowest * 2));
    }
  } else {
    tick_ = std::max(microseconds(250'000), slowest);  // STATUS only
  }
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "contourd-sd");
    run();
  });
}

ServiceNotifier::~ServiceNotifier() { stop(); }

void ServiceNotifier::stop() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (stop_requested_) return;
    stop_requested_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  socket_.send("STOPPING=1\nSTATUS=stopping: STOP sent to the robot, telemetry being written");
}

std::string ServiceNotifier::status_text(bool stalled, double stalled_s) const {
  char stall[160];
  if (stalled) {
    std::snprintf(stall, sizeof stall, "cycle hung: no progress for %.1f s%s", stalled_s,
                  options_.watchdog ? "; watchdog not fed, systemd will restart the service"
                                    : "; no watchdog configured (WatchdogSec)");
    return stall;
  }
  if (progress_.synced_cycles.load(std::memory_order_relaxed) == 0) {
    return "waiting for the first sync from " + options_.waiting_for;
  }
  const runtime::Fault fault = progress_.fault.load(std::memory_order_relaxed);
  std::string s = std::string("state ") +
                  runtime::to_string(progress_.state.load(std::memory_order_relaxed)) + ", ";
  if (fault == runtime::Fault::none) return s + "no fault";
  return s + "fault " + runtime::to_string(fault) +
         " latched (clear its cause; reset: systemctl kill -s USR1 contourd, or the HMI)";
}

void ServiceNotifier::run() {
  using clock = std::chrono::steady_clock;
  std::uint64_t last_heartbeat = progress_.heartbeat.load(std::memory_order_relaxed);
  clock::time_point last_progress = clock::now();
  bool ready = false;
  bool stalled = false;
  std::string last_status;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (wake_.wait_for(lock, tick_, [this] { return stop_requested_; })) return;
    }
    const clock::time_point now = clock::now();
    const std::uint64_t heartbeat = progress_.heartbeat.load(std::memory_order_relaxed);
    const bool advanced = heartbeat != last_heartbeat;
    last_heartbeat = heartbeat;
    const double since_s = std::chrono::duration<double>(now - last_progress).count();
    if (advanced) last_progress = now;
    // Not yet started (devices opened, real-time settings being applied) is no stall.
    const bool started = heartbeat != 0;

    if (started && !advanced && !stalled) {
      stalled = true;
      spdlog::error("cycle hung: no progress for {:.1f} s{}", since_s,
                    options_.watchdog ? "; not feeding systemd's watchdog" : "");
    } else if (advanced && stalled) {
      stalled = false;
      spdlog::warn("cycle going again after {:.1f} s without progress", since_s);
    }
    const double stalled_s = since_s;

    std::string message;
    if (!ready && !stalled && progress_.synced_cycles.load(std::memory_order_relaxed) > 0) {
      ready = true;
      message = "READY=1\n";
    }
    const std::string status = status_text(stalled, stalled_s);
    // A stall's text changes with its duration: sent on every tick, the others on change.
    if (status != last_status || stalled) {
      message += "STATUS=" + status + "\n";
      last_status = status;
    }
    if (options_.watchdog && advanced) message += "WATCHDOG=1\n";
    if (!message.empty()) {
      message.pop_back();
      socket_.send(message);
    }
  }
}

}  // namespace contourd::daemon
