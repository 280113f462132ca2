#pragma once
// The page's actions, done the way the other operator inputs are: a reset or a stop is a
// lock-free flag the cycle takes at its next iteration, a reload is a SIGHUP to this process
// (taken by the signal thread, which does the reload and reports it on the settings board).
#include <unistd.h>

#include <csignal>

#include "contourd/hmi/server.hpp"
#include "contourd/runtime/cycle.hpp"

namespace contourd::daemon {

class HmiActions final : public hmi::ActionTarget {
 public:
  explicit HmiActions(runtime::CycleInputs& inputs) : inputs_(inputs) {}
  void request_reset() override { inputs_.reset_request.store(true); }
  void request_stop() override { inputs_.operator_stop.store(true); }
  void request_reload() override { ::kill(::getpid(), SIGHUP); }

 private:
  runtime::CycleInputs& inputs_;
};

}  // namespace contourd::daemon
