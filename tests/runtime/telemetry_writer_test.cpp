// The writer thread's idle sleep: long enough to cost little, short enough that the queue never
// fills while it sleeps. And the CSV's rotation: real files in a temp dir, every record queued
// before the writer starts and written by stop(), so nothing depends on timing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "contourd/runtime/telemetry_writer.hpp"

namespace contourd::runtime {
namespace {

namespace fs = std::filesystem;
using std::chrono::microseconds;
using std::chrono::milliseconds;

TEST(TelemetryWriterIdleSleep, IsATenthOfASecondWhenTheQueueHoldsSecondsOfRows) {
  EXPECT_EQ(TelemetryWriter::idle_sleep_for(4096, 0.150), milliseconds(100));
  EXPECT_EQ(TelemetryWriter::idle_sleep_for(4096, 0.001), milliseconds(100));
  // 256 records at 1 ms fill in 256 ms: a look every 64 ms.
  EXPECT_EQ(TelemetryWriter::idle_sleep_for(256, 0.001), milliseconds(64));
}

TEST(TelemetryWriterIdleSleep, WakesBeforeASmallQueueIsAQuarterFull) {
  // 16 records at 1 ms fill in 16 ms: the writer looks every 4 ms.
  EXPECT_EQ(TelemetryWriter::idle_sleep_for(16, 0.001), milliseconds(4));
  // Never below half a millisecond, whatever the numbers.
  EXPECT_EQ(TelemetryWriter::idle_sleep_for(16, 0.0001), microseconds(500));
}

TEST(TelemetryWriterRotation, RotatedPathsAreNumberedAfterTheName) {
  EXPECT_EQ(TelemetryWriter::rotated_path("/var/lib/contourd/contourd.csv", 0),
            "/var/lib/contourd/contourd.csv");
  EXPECT_EQ(TelemetryWriter::rotated_path("run.csv", 1), "run.csv.1");
  EXPECT_EQ(TelemetryWriter::rotated_path("run.csv", 12), "run.csv.12");
}

class TelemetryWriterFiles : public ::testing::Test {
 protected:
  TelemetryWriterFiles() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern =
        std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/contourd-rot-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) ADD_FAILURE() << "mkdtemp " << pattern;
    dir_ = pattern;
    csv_ = dir_ + "/run.csv";
  }
  ~TelemetryWriterFiles() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// Queues records with cycles first .. first+n-1, then lets a writer write them all.
  struct Run {
    std::uint64_t written, lost, rotations, rotation_errors, dropped;
  };
  Run write(std::uint64_t first, std::uint64_t n, const TelemetryRotation& rotation) {
    TelemetryChannel channel(n + 16);
    for (std::uint64_t c = first; c < first + n; ++c) {
      TelemetryRecord r;
      r.cycle = c;
      r.t_s = static_cast<double>(c) * 0.15;
      r.seq = static_cast<std::uint32_t>(c);
      channel.push(r);
    }
    util::Result<std::unique_ptr<TelemetryWriter>> opened =
        TelemetryWriter::open(channel, csv_, milliseconds(1), nullptr, rotation);
    EXPECT_TRUE(opened.ok()) << opened.error();
    if (!opened.ok()) return Run{};
    TelemetryWriter& writer = *opened.value();
    writer.stop();  // writes everything still queued
    return Run{writer.rows_written(), writer.rows_lost(), writer.rotations(),
               writer.rotation_errors(), channel.dropped_records()};
  }

  static std::string read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static void put(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
  }
  static std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  }
  /// The cycle column of each row (the lines after the header).
  static std::vector<std::uint64_t> cycles(const std::string& text) {
    std::vector<std::uint64_t> out;
    const std::vector<std::string> all = lines(text);
    for (std::size_t i = 1; i < all.size(); ++i) {
      const std::size_t a = all[i].find(',');
      const std::size_t b = all[i].find(',', a + 1);
      out.push_back(std::stoull(all[i].substr(a + 1, b - a - 1)));
    }
    return out;
  }
  std::set<std::string> names() const {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.insert(e.path().filename().string());
    return out;
  }
  std::string rotated(int k) const { return TelemetryWriter::rotated_path(csv_, k); }
  /// X starts with the header, holds at most `limit` bytes plus a row, and its rows are
  /// consecutive cycles ending with the last of the n written.
  void expect_newest_rows_within(std::uint64_t limit, std::uint64_t n) const {
    const std::string text = read(csv_);
    const std::vector<std::string> all = lines(text);
    ASSERT_GE(all.size(), 2u);
    EXPECT_EQ(all[0], TelemetryWriter::csv_header());
    EXPECT_LE(text.size(), limit + all[1].size() + 2);
    const std::vector<std::uint64_t> c = cycles(text);
    for (std::size_t i = 1; i < c.size(); ++i) ASSERT_EQ(c[i], c[i - 1] + 1) << i;
    EXPECT_EQ(c.back(), n - 1);
  }

  std::string dir_;
  std::string csv_;
};

TEST_F(TelemetryWriterFiles, ATinyLimitKeepsKeepFilesPlusOneOfConsecutiveRows) {
  const TelemetryRotation rotation{.size_mb = 0.01, .keep_files = 3, .at_start = true};
  const std::uint64_t limit = 10000;  // 0.01 MB
  const std::uint64_t n = 2000;       // some 50 files' worth of rows
  const Run run = write(1000, n, rotation);
  EXPECT_EQ(run.dropped, 0u);
  EXPECT_EQ(run.written, n);  // right across the rotations, deleted files included
  EXPECT_EQ(run.lost, 0u);
  EXPECT_EQ(run.rotation_errors, 0u);
  EXPECT_GT(run.rotations, 10u);

  // X, X.1, X.2, X.3 and nothing else: the older files were deleted.
  EXPECT_EQ(names(), (std::set<std::string>{"run.csv", "run.csv.1", "run.csv.2", "run.csv.3"}));

  // Oldest first: X.3, X.2, X.1, X.
  std::vector<std::uint64_t> kept;
  std::size_t longest_row = 0;
  for (int k = rotation.keep_files; k >= 0; --k) {
    const std::string text = read(rotated(k));
    const std::vector<std::string> all = lines(text);
    ASSERT_GE(all.size(), 2u) << rotated(k);
    EXPECT_EQ(all[0], TelemetryWriter::csv_header()) << rotated(k);
    for (std::size_t i = 1; i < all.size(); ++i) longest_row = std::max(longest_row, all[i].size());
    // A rotated file reached the limit; none grew past it by more than one row.
    if (k > 0) {
      EXPECT_GE(text.size(), limit) << rotated(k);
    }
    EXPECT_LE(text.size(), limit + longest_row + 1) << rotated(k);
    for (const std::uint64_t c : cycles(text)) kept.push_back(c);
  }
  ASSERT_FALSE(kept.empty());
  for (std::size_t i = 1; i < kept.size(); ++i) ASSERT_EQ(kept[i], kept[i - 1] + 1) << i;
  EXPECT_EQ(kept.back(), 1000 + n - 1);  // the newest rows are in X
  EXPECT_LT(kept.size(), n);             // and the oldest are gone
}

TEST_F(TelemetryWriterFiles, RotateAtStartKeepsThePreviousRunAsDotOne) {
  const std::string previous = std::string(TelemetryWriter::csv_header()) + "\nthe previous run\n";
  put(csv_, previous);
  put(rotated(1), "the run before\n");
  const Run run = write(0, 5, TelemetryRotation{.size_mb = 100, .keep_files = 2, .at_start = true});
  EXPECT_EQ(run.written, 5u);
  EXPECT_EQ(run.rotations, 1u);
  EXPECT_EQ(run.rotation_errors, 0u);
  EXPECT_EQ(read(rotated(1)), previous);
  EXPECT_EQ(read(rotated(2)), "the run before\n");
  EXPECT_EQ(cycles(read(csv_)), (std::vector<std::uint64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(lines(read(csv_))[0], TelemetryWriter::csv_header());
}

TEST_F(TelemetryWriterFiles, AnEmptyPreviousFileIsNotRotated) {
  put(csv_, "");
  const Run run = write(0, 3, TelemetryRotation{.size_mb = 100, .keep_files = 2, .at_start = true});
  EXPECT_EQ(run.rotations, 0u);
  EXPECT_EQ(names(), std::set<std::string>{"run.csv"});
  EXPECT_EQ(cycles(read(csv_)), (std::vector<std::uint64_t>{0, 1, 2}));
}

TEST_F(TelemetryWriterFiles, WithoutRotateAtStartThePreviousFileIsOverwritten) {
  put(csv_, "the previous run\n");
  const Run run =
      write(7, 3, TelemetryRotation{.size_mb = 100, .keep_files = 2, .at_start = false});
  EXPECT_EQ(run.rotations, 0u);
  EXPECT_EQ(names(), std::set<std::string>{"run.csv"});
  const std::string text = read(csv_);
  EXPECT_EQ(text.find("the previous run"), std::string::npos);
  EXPECT_EQ(lines(text)[0], TelemetryWriter::csv_header());
  EXPECT_EQ(cycles(text), (std::vector<std::uint64_t>{7, 8, 9}));
}

TEST_F(TelemetryWriterFiles, KeepFilesZeroKeepsOnlyTheCurrentFile) {
  put(csv_, "the previous run\n");  // nowhere to keep it: overwritten
  const std::uint64_t limit = 5000;
  const std::uint64_t n = 500;
  const Run run =
      write(0, n, TelemetryRotation{.size_mb = 0.005, .keep_files = 0, .at_start = true});
  EXPECT_EQ(run.written, n);
  EXPECT_EQ(run.lost, 0u);
  EXPECT_EQ(run.rotation_errors, 0u);
  EXPECT_GT(run.rotations, 5u);
  EXPECT_EQ(names(), std::set<std::string>{"run.csv"});
  expect_newest_rows_within(limit, n);
}

TEST_F(TelemetryWriterFiles, ARotationThatFailsKeepsWritingWithinTheLimit) {
  // X.1 is a directory that is not empty: it can be neither deleted nor replaced by X, so every
  // rotation fails; the writer starts X afresh instead and the disk stays bounded.
  fs::create_directory(rotated(1));
  put(rotated(1) + "/keep", "x");
  const std::uint64_t limit = 5000;
  const std::uint64_t n = 300;
  const Run run =
      write(0, n, TelemetryRotation{.size_mb = 0.005, .keep_files = 1, .at_start = true});
  EXPECT_EQ(run.written, n);
  EXPECT_EQ(run.lost, 0u);
  EXPECT_GT(run.rotation_errors, 0u);
  EXPECT_EQ(run.rotations, 0u);
  EXPECT_TRUE(fs::is_directory(rotated(1)));
  EXPECT_EQ(names(), (std::set<std::string>{"run.csv", "run.csv.1"}));
  expect_newest_rows_within(limit, n);
}

TEST_F(TelemetryWriterFiles, ACsvThatCannotBeOpenedIsOneMessageNamingTheKeyAndThePath) {
  TelemetryChannel channel(16);
  const std::string nowhere = dir_ + "/missing/run.csv";
  const util::Result<std::unique_ptr<TelemetryWriter>> opened =
      TelemetryWriter::open(channel, nowhere);
  ASSERT_FALSE(opened.ok());
  EXPECT_EQ(opened.error(), "telemetry.csv_path: " + nowhere +
                                ": cannot open for writing: No such file or directory");
  EXPECT_EQ(names(), std::set<std::string>{}) << "nothing created";
}

TEST_F(TelemetryWriterFiles, ADeviceIsNeverRotated) {
  // Through a symlink in the temp dir, so that a bug would rename the link, not /dev/null.
  fs::create_symlink("/dev/null", csv_);
  const Run run =
      write(0, 200, TelemetryRotation{.size_mb = 0.001, .keep_files = 2, .at_start = true});
  EXPECT_EQ(run.written, 200u);
  EXPECT_EQ(run.rotations, 0u);
  EXPECT_EQ(run.rotation_errors, 0u);
  EXPECT_EQ(names(), std::set<std::string>{"run.csv"});
  EXPECT_TRUE(fs::is_symlink(csv_));
}

}  // namespace
}  // namespace contourd::runtime
