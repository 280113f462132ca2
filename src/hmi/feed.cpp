#include "contourd/hmi/feed.hpp"

#include <algorithm>

namespace contourd::hmi {

void Feed::record(const runtime::TelemetryRecord& r) {
  ++next_.records;
  next_.last = r;
  if (r.overrun) ++next_.overruns;
  if (r.reset_requested) next_.reset_taken = TakenRequest{next_.records, r};
  if (r.stop_requested) next_.stop_taken = TakenRequest{next_.records, r};
  const bool in_fault = r.state == runtime::State::fault;
  if (in_fault && !next_.fault_latched) {
    next_.fault_t_s = r.t_s;
    next_.fault_cycle = r.cycle;
  }
  next_.fault_latched = in_fault;
  // Two alternating windows: the maximum covers at least the last second, at most two.
  if (r.t_s - window_start_s_ >= late_window_s) {
    previous_window_late_us_ = window_late_us_;
    window_late_us_ = 0;
    window_start_s_ = r.t_s;
  }
  if (r.synced) window_late_us_ = std::max(window_late_us_, r.late_us);
  next_.late_max_ms =
      static_cast<double>(std::max(window_late_us_, previous_window_late_us_)) * 1e-3;
  buffer_.write(next_);
}

}  // namespace contourd::hmi
