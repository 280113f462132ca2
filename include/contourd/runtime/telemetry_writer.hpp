#pragma once
// The logger thread: drains the TelemetryChannel, writes one CSV row per cycle record and hands
// log events to spdlog (console or journald). Runs at normal priority, off the cycle.
//
// A CSV that cannot be written (a full disk, an I/O error) does not stop the daemon: the
// telemetry is a record, not an input of the control. The error is logged when it happens and
// then at most every telemetry_error_report_s with the count so far; rows whose write failed
// (all rows buffered since the last successful flush) are counted as lost, never as written.
//
// Rotation (TelemetryRotation; telemetry.rotate_size_mb, keep_files, rotate_at_start), logrotate
// style, on this thread only: the current file is X, the rotated ones X.1 (newest) ... X.N
// (N = keep_files). Once the bytes written to X (what fprintf reports, header included) reach
// the limit, before the next row (a row is never split): X is flushed, X.N deleted, X.k renamed
// X.k+1 from the oldest down, X renamed X.1, a new X opened with the header, the old stream
// closed; one info line per rotation. keep_files 0: X is started afresh instead (truncated in
// place). Every file starts with the header. Only a regular file is rotated (a device such as
// /dev/null or /dev/full, or a FIFO, is written as before). At start, with at_start and a
// non-empty regular X, X is rotated before it is opened; otherwise it is overwritten.
//
// Rotation failures never stop the daemon and never lift the bound on the disk: each is logged
// with the path and errno text (then at most every telemetry_error_report_s, with the count of
// failures so far). A rotated file that cannot be deleted or renamed is left for the next rename
// to overwrite. If X cannot be renamed, or the new X cannot be opened (then X.1 is renamed
// back to X first), the writer keeps the stream it holds and starts it afresh in place, as
// keep_files 0 does: that file's rows are discarded, never an unbounded file kept. At start a
// failed rotation means X is overwritten, as with at_start false.
//
// Accounting: a row counts as written once flushed to a file, as lost when that write failed;
// rows that a rotation later deletes or discards (X.N, a file started afresh) stay written.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <thread>

#include "contourd/runtime/telemetry.hpp"
#include "contourd/util/result.hpp"

namespace contourd::runtime {

/// How the CSV is rotated (the defaults are telemetry.*'s in config/contourd.yaml).
struct TelemetryRotation {
  double size_mb = 100.0;  ///< rotate once X holds this many MB (1 MB = 1000000 bytes); > 0
  int keep_files = 10;     ///< rotated files kept besides X; 0: X is started afresh
  bool at_start = true;    ///< a non-empty X from the previous run becomes X.1
  bool operator==(const TelemetryRotation&) const = default;
};

class TelemetryWriter {
 public:
  /// Opens csv_path (empty: no CSV), after rotating it per rotation.at_start, and starts the
  /// thread; fails with the key, the path and the errno text when it cannot be opened.
  /// idle_sleep: how long the thread sleeps when it finds the channel empty
  /// (idle_sleep_for gives the daemon's choice).
  /// tap (may be null) sees every record after its row.
  static util::Result<std::unique_ptr<TelemetryWriter>> open(
      TelemetryChannel& channel, const std::string& csv_path,
      std::chrono::nanoseconds idle_sleep = std::chrono::milliseconds(5),
      TelemetryTap* tap = nullptr, const TelemetryRotation& rotation = {});
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  /// Stop the thread after writing everything still queued; flushes and closes the CSV.
  void stop();
  /// Rows that reached the CSV (all rows drained when there is no CSV).
  std::uint64_t rows_written() const { return rows_.load(); }
  /// Rows whose write to the CSV failed.
  std::uint64_t rows_lost() const { return lost_.load(); }
  /// Rotations done: mid-run (X renamed to X.1, or with keep_files 0 started afresh), and at
  /// start the previous run's X renamed to X.1.
  std::uint64_t rotations() const { return rotations_.load(); }
  /// Rotation steps that failed (a rename, a delete, an open).
  std::uint64_t rotation_errors() const { return rotation_errors_.load(); }

  /// "X.k": the k-th rotated file of `csv_path` (k = 0: X itself).
  static std::string rotated_path(const std::string& csv_path, int k);

  static constexpr double telemetry_error_report_s = 10.0;

  /// Up to 100 ms (a log line reaches the journal that much later at most; each wake-up costs
  /// tens of µs of CPU, and waking every 5 ms was 0.26 % of a core at 150 ms) but at most a
  /// quarter of the time the queue takes to fill at one record per cycle, so a small queue at a
  /// short cycle never overflows while the writer sleeps.
  static std::chrono::nanoseconds idle_sleep_for(std::size_t queue_capacity, double period_s);

  static const char* csv_header();

 private:
  TelemetryWriter(TelemetryChannel& channel, const std::string& csv_path,
                  std::chrono::nanoseconds idle_sleep, TelemetryTap* tap,
                  const TelemetryRotation& rotation);
  /// The start-up part of open(): the previous run's file rotated, the CSV opened, its header.
  util::Status open_csv();
  void run();
  bool drain();
  void write_row(const TelemetryRecord& r);
  /// Flushes the CSV; counts the rows buffered since the last flush as written or as lost.
  void flush();
  void count_lost(std::uint64_t rows, int error);
  /// The byte limit of one file (rotation_.size_mb, at least 1 byte).
  std::uint64_t limit_bytes() const;
  /// Writes the header to csv_ and counts its bytes.
  void write_header();
  /// Deletes X.N and renames X.k to X.k+1 (k = N-1 .. 1): room for a new X.1.
  void shift_rotated();
  /// Mid-run rotation of the open X (see the header comment).
  void rotate();
  /// Truncates the file csv_ holds and starts it again with the header.
  void restart_in_place();
  /// Logs a failed rotation step, "path: what failed: strerror(error)then" (rate-limited), and
  /// counts it.
  void rotation_error(const std::string& path, const std::string& what, int error,
                      std::string_view then = {});

  TelemetryChannel& channel_;
  std::string csv_path_;
  std::FILE* csv_ = nullptr;
  TelemetryRotation rotation_;
  bool rotatable_ = false;   ///< csv_ is a regular file (a device or FIFO is never rotated)
  std::uint64_t bytes_ = 0;  ///< written to the current file, header included
  std::chrono::nanoseconds idle_sleep_;
  TelemetryTap* tap_;
  std::uint64_t unflushed_ = 0;  ///< rows in the stdio buffer, not yet known to be on disk
  std::chrono::steady_clock::time_point last_report_{};
  bool reported_ = false;
  std::chrono::steady_clock::time_point last_rotation_report_{};
  bool rotation_reported_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> rows_{0};
  std::atomic<std::uint64_t> lost_{0};
  std::atomic<std::uint64_t> rotations_{0};
  std::atomic<std::uint64_t> rotation_errors_{0};
  std::thread thread_;
};

}  // namespace contourd::runtime
