#pragma once
// What the cycle tells a supervisor about itself (the daemon's systemd notifier): a heartbeat
// and the state it is in. Written by the cycle thread with relaxed atomic stores only (no system
// call, no lock), read by any thread. A heartbeat that stops advancing is a hung cycle.
#include <atomic>
#include <cstdint>

#include "contourd/runtime/fault.hpp"
#include "contourd/runtime/state_machine.hpp"

namespace contourd::runtime {

struct CycleProgress {
  /// Advances when the cycle starts running, at the end of every cycle and at every slice (at
  /// most 50 ms) of a long wait for the sync, so it moves while the thread is alive even when no
  /// sync comes; 0: not started yet.
  std::atomic<std::uint64_t> heartbeat{0};
  std::atomic<std::uint64_t> cycles{0};         ///< cycles completed, synced or timed out
  std::atomic<std::uint64_t> synced_cycles{0};  ///< of those, cycles that began with a sync
  std::atomic<State> state{State::waiting_for_robot};
  std::atomic<Fault> fault{Fault::none};  ///< the latched fault
};

}  // namespace contourd::runtime
