#pragma once
// The logger thread: drains the TelemetryChannel, writes one CSV row per cycle record and hands
// log events to spdlog (console or journald). Runs at normal priority, off the cycle.
//
// A CSV that cannot be written (a full disk, an I/O error) does not stop the daemon: the
// telemetry is a record, not an input of the control. The error is logged when it happens and
// then at most every telemetry_error_report_s with the count so far; rows whose write failed
// (all rows buffered since the last successful flush) are counted as lost, never as written.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "contourd/runtime/telemetry.hpp"

namespace contourd::runtime {

class TelemetryWriter {
 public:
  /// Opens csv_path (empty: no CSV). Throws std::runtime_error with the path and errno text.
  /// idle_sleep: how long the thread sleeps when it finds the channel empty
  /// (idle_sleep_for gives the daemon's choice).
  /// tap (may be null) sees every record after its row.
  TelemetryWriter(TelemetryChannel& channel, const std::string& csv_path,
                  std::chrono::nanoseconds idle_sleep = std::chrono::milliseconds(5),
                  TelemetryTap* tap = nullptr);
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  /// Stop the thread after writing everything still queued; flushes and closes the CSV.
  void stop();
  /// Rows that reached the CSV (all rows drained when there is no CSV).
  std::uint64_t rows_written() const { return rows_.load(); }
  /// Rows whose write to the CSV failed.
  std::uint64_t rows_lost() const { return lost_.load(); }

  static constexpr double telemetry_error_report_s = 10.0;

  /// Up to 100 ms (a log line reaches the journal that much later at most; each wake-up costs
  /// tens of µs of CPU, and waking every 5 ms was 0.26 % of a core at 150 ms) but at most a
  /// quarter of the time the queue takes to fill at one record per cycle, so a small queue at a
  /// short cycle never overflows while the writer sleeps.
  static std::chrono::nanoseconds idle_sleep_for(std::size_t queue_capacity, double period_s);

  static const char* csv_header();

 private:
  void run();
  bool drain();
  void write_row(const TelemetryRecord& r);
  /// Flushes the CSV; counts the rows buffered since the last flush as written or as lost.
  void flush();
  void count_lost(std::uint64_t rows, int error);

  TelemetryChannel& channel_;
  std::string csv_path_;
  std::FILE* csv_ = nullptr;
  std::chrono::nanoseconds idle_sleep_;
  TelemetryTap* tap_;
  std::uint64_t unflushed_ = 0;  ///< rows in the stdio buffer, not yet known to be on disk
  std::chrono::steady_clock::time_point last_report_{};
  bool reported_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> rows_{0};
  std::atomic<std::uint64_t> lost_{0};
  std::thread thread_;
};

}  // namespace contourd::runtime
