#include "signals.hpp"

#include <spdlog/spdlog.h>

#include <pthread.h>

#include <csignal>
#include <ctime>

#include "contourd/config/loader.hpp"

namespace contourd::daemon {
namespace {

// Sent by the destructor to the signal thread itself, so that it stops at once instead of at its
// next tick (a stop used to wait up to 100 ms for it).
int wake_signal() { return SIGRTMIN; }

sigset_t handled_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  sigaddset(&set, SIGUSR1);
  sigaddset(&set, wake_signal());
  return set;
}

}  // namespace

void block_signals() {
  const sigset_t set = handled_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

SignalThread::SignalThread(config::Sources sources, const config::Config& running,
                           runtime::CycleInputs& inputs, runtime::TelemetryChannel& telemetry,
                           hmi::SettingsBoard& settings)
    : sources_(std::move(sources)),
      running_(running),
      inputs_(inputs),
      telemetry_(telemetry),
      settings_(settings),
      thread_([this] { run(); }) {}

SignalThread::~SignalThread() {
  quit_.store(true);
  pthread_kill(thread_.native_handle(), wake_signal());  // blocked there: pending until waited
  thread_.join();
}

void SignalThread::run() {
  pthread_setname_np(pthread_self(), "contourd-sig");
  const sigset_t set = handled_signals();
  const timespec tick{1, 0};  // a safety net only: the destructor wakes the thread
  while (!quit_.load()) {
    const int sig = sigtimedwait(&set, nullptr, &tick);
    if (sig == SIGINT || sig == SIGTERM) {
      spdlog::info("{} received: stopping", sig == SIGINT ? "SIGINT" : "SIGTERM");
      inputs_.stop.store(true);
    } else if (sig == SIGHUP) {
      reload();
    } else if (sig == SIGUSR1) {
      spdlog::info("SIGUSR1 received: fault reset requested");
      inputs_.reset_request.store(true);
    }
  }
}

namespace {

/// The sections of `next` that differ from `running` outside what a reload applies
/// (control.*, motion.*), as "cycle, robot"; "" when there are none.
std::string sections_needing_restart(const config::Config& running, const config::Config& next) {
  std::string changed;
  const auto note = [&](bool differs, const char* section) {
    if (!differs) return;
    if (!changed.empty()) changed += ", ";
    changed += section;
  };
  note(next.cycle != running.cycle, "cycle");
  note(next.joystick != running.joystick, "joystick");
  note(next.sensors != running.sensors, "sensors");
  note(next.robot != running.robot, "robot");
  note(next.sync != running.sync, "sync");
  note(next.telemetry != running.telemetry, "telemetry");
  note(next.hmi != running.hmi, "hmi");
  note(next.safety != running.safety, "safety");
  note(next.realtime != running.realtime, "realtime");
  note(next.service != running.service, "service");
  note(next.test_signal != running.test_signal, "test_signal");
  return changed;
}

}  // namespace

void SignalThread::reload() {
  const config::LoadResult result = config::load(sources_);
  if (!result.ok()) {
    spdlog::error("SIGHUP: {} is invalid; keeping the running settings:\n{}", sources_.describe(),
                  result.error().str());
    settings_.reload_refused(sources_.describe() + " is invalid; the running settings are kept:\n" +
                             result.error().str());
    return;
  }
  const config::Config& next = result.value();
  // control.* and motion.* change at run time (a new mode through `ready`, stick in neutral);
  // everything else needs a restart, and saying so beats silently ignoring an edit.
  const std::string restart = sections_needing_restart(running_, next);
  std::string outcome = "gains and motion reloaded from " + sources_.describe();
  if (!restart.empty()) {
    outcome += "; changes to " + restart + " take effect on restart";
    spdlog::warn(
        "SIGHUP: {}: changes to {} take effect on restart; only control.* and motion.* "
        "are reloaded",
        sources_.describe(), restart);
  }
  if (next.motion.mode != running_.motion.mode) {
    spdlog::info("SIGHUP: mode {} -> {}: the robot holds until the stick is seen in neutral",
                 control::to_string(running_.motion.mode), control::to_string(next.motion.mode));
  }
  inputs_.settings.write(runtime::ReloadableSettings{next.control, next.motion});
  running_.control = next.control;
  running_.motion = next.motion;
  spdlog::info("SIGHUP: gains and motion reloaded from {}; applied at the next cycle boundary",
               sources_.describe());
  settings_.reload_accepted(next.control, outcome);
}

}  // namespace contourd::daemon
