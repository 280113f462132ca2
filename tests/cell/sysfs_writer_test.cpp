// The ADC model and the IIO sysfs tree: hand-computed counts, noise statistics, clipping, and
// files replaced atomically.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cell_fixture.hpp"
#include "contourd/cell/sim/sysfs_writer.hpp"

namespace contourd::cell {
namespace {

using test::TempDir;

SensorParams noiseless_sensors() {
  SensorParams p = test::shipped_tool().sensors;
  p.noise_counts_rms = 0.0;
  return p;
}

TEST(Adc, CountsFollowTheChannelMaps) {
  Adc adc(noiseless_sensors(), 1);
  // dz +2 mm: 1650 + 150*2 = 1950 mV = 2420.4 counts; theta_x -3: 1350 mV = 1675.6;
  // theta_y +5 on the reversed channel: 1650 - 500 = 1150 mV = 1427.4 (0.8056640625 mV/count).
  const AdcCounts c = adc.sample({2.0, -3.0, 5.0});
  EXPECT_EQ(c.raw[0], 2420);
  EXPECT_EQ(c.raw[1], 1676);
  EXPECT_EQ(c.raw[2], 1427);
  // Beyond the input range the ADC saturates.
  const AdcCounts s = adc.sample({20.0, -30.0, 0.0});
  EXPECT_EQ(s.raw[0], 4095);
  EXPECT_EQ(s.raw[1], 0);
}

TEST(Adc, NoiseIsSeededAndHasTheConfiguredSpread) {
  const SensorParams p = test::shipped_tool().sensors;  // 1 count rms
  Adc a(p, 9), b(p, 9);
  const JointPositions j{1.0, 2.0, -1.0};
  const double exact = (1650.0 + 150.0 * j.dz_mm) / (3300.0 / 4096.0);  // 2234.18 counts
  double sum = 0, sum2 = 0;
  constexpr int n = 4000;
  for (int i = 0; i < n; ++i) {
    const AdcCounts x = a.sample(j);
    EXPECT_EQ(x.raw, b.sample(j).raw);
    const double d = x.raw[0] - exact;
    sum += d;
    sum2 += d * d;
  }
  // The noise dithers the rounding: the mean is the exact value, the spread 1 count plus the
  // quantisation (sqrt(1 + 1/12) ~ 1.04).
  EXPECT_NEAR(sum / n, 0.0, 0.1);
  EXPECT_NEAR(std::sqrt(sum2 / n), 1.04, 0.1);
}

TEST(SysfsWriter, WritesTheIioTree) {
  TempDir dir;
  auto created = SysfsWriter::create(dir.file("root"), noiseless_sensors());
  ASSERT_TRUE(created.ok()) << created.error();
  SysfsWriter& w = *created.value();
  const std::string dev = dir.file("root/iio:device0");
  EXPECT_EQ(w.device_dir(), dev);
  EXPECT_EQ(test::read_text(dev + "/name"), "contour-cell-adc\n");
  EXPECT_EQ(test::read_text(dev + "/in_voltage_scale"), "0.805664062\n");
  ASSERT_TRUE(w.write(AdcCounts{{2420, 1676, 1427}}));
  EXPECT_EQ(test::read_text(dev + "/in_voltage0_raw"), "2420\n");
  EXPECT_EQ(test::read_text(dev + "/in_voltage1_raw"), "1676\n");
  EXPECT_EQ(test::read_text(dev + "/in_voltage2_raw"), "1427\n");
  // Only the attribute files remain: the temporaries were renamed over them.
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dev)) {
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
    ++files;
  }
  EXPECT_EQ(files, 5u);
}

TEST(SysfsWriter, ReplacesFilesAtomically) {
  TempDir dir;
  auto created = SysfsWriter::create(dir.file("root"), noiseless_sensors());
  ASSERT_TRUE(created.ok()) << created.error();
  const std::unique_ptr<SysfsWriter> w = created.take();
  const std::string raw = dir.file("root/iio:device0/in_voltage0_raw");
  ASSERT_TRUE(w->write(AdcCounts{{7, 7, 7}}));
  struct stat before {};
  ::stat(raw.c_str(), &before);
  ASSERT_TRUE(w->write(AdcCounts{{4000, 7, 7}}));
  struct stat after {};
  ::stat(raw.c_str(), &after);
  EXPECT_NE(before.st_ino, after.st_ino);  // a new file took the name: rename, not rewrite

  // A reader racing the writer sees one whole value or the other, never a part.
  std::atomic<bool> stop{false};
  std::atomic<int> bad{0}, reads{0};
  std::thread reader([&] {
    while (!stop) {
      const std::string s = test::read_text(raw);
      if (s != "7\n" && s != "4000\n") ++bad;
      ++reads;
    }
  });
  for (int i = 0; i < 1000; ++i) ASSERT_TRUE(w->write(AdcCounts{{i % 2 ? 7 : 4000, 7, 7}}));
  stop = true;
  reader.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_GT(reads.load(), 0);
}

TEST(SysfsWriter, ReportsAnUnwritableRoot) {
  TempDir dir;
  const std::string file = dir.write("plain-file", "");
  auto created = SysfsWriter::create(file, noiseless_sensors());
  ASSERT_FALSE(created.ok());
  EXPECT_NE(created.error().find("cannot create the sensor directory " + file + "/iio:device0"),
            std::string::npos)
      << created.error();
}

}  // namespace
}  // namespace contourd::cell
