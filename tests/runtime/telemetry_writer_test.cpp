// The writer thread's idle sleep: long enough to cost little, short enough that the queue never
// fills while it sleeps.
#include <gtest/gtest.h>

#include <chrono>

#include "contourd/runtime/telemetry_writer.hpp"

namespace contourd::runtime {
namespace {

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

}  // namespace
}  // namespace contourd::runtime
