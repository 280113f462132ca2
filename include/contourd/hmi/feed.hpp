#pragma once
// The HMI's view of the cycle. The logger thread hands every telemetry record to Feed::record()
// (a runtime::TelemetryTap, called after the record's CSV row); Feed adds what one record cannot
// say (when the fault latched, the worst lateness of the last second, the overruns so far) and
// publishes one plain Sample through a latest-value buffer, which the HMI thread reads at its own
// pace. The cycle is not involved beyond the record it already pushes: it never waits for the
// page, and nothing here allocates.
#include <cstdint>

#include "contourd/runtime/telemetry.hpp"
#include "contourd/util/latest_value.hpp"

namespace contourd::hmi {

/// The record of the newest cycle that took a request (reset or stop): its outcome.
struct TakenRequest {
  std::uint64_t record = 0;  ///< which record (Sample::records when it came); 0: none yet
  runtime::TelemetryRecord at;
};

struct Sample {
  std::uint64_t records = 0;  ///< records seen so far (0: the cycle has not run yet)
  runtime::TelemetryRecord last;
  bool fault_latched = false;  ///< last.state is fault; then fault_t_s and fault_cycle say when
  double fault_t_s = 0;        ///< run time of the first cycle in the fault state
  std::uint64_t fault_cycle = 0;
  double late_max_ms = 0;  ///< the worst wake-up lateness over the last one to two seconds
  std::uint64_t overruns = 0;
  TakenRequest reset_taken;  ///< kept here: the buffer may skip the record itself
  TakenRequest stop_taken;
};

class Feed final : public runtime::TelemetryTap {
 public:
  /// The logger thread (the buffer's one writer).
  void record(const runtime::TelemetryRecord& r) override;
  /// The HMI thread (the buffer's one reader).
  Sample latest() { return buffer_.read(); }

 private:
  static constexpr double late_window_s = 1.0;
  util::LatestValue<Sample> buffer_;
  Sample next_;  // writer side
  double window_start_s_ = 0;
  std::int64_t window_late_us_ = 0;
  std::int64_t previous_window_late_us_ = 0;
};

}  // namespace contourd::hmi
