// IioToolSensors against a temporary sysfs-like tree: device selection, scale/offset precedence,
// calibration arithmetic, and every start-up error and cycle-time fault.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>

#include "contourd/io/iio_tool_sensors.hpp"
#include "sysfs_tree.hpp"

namespace contourd::io {
namespace {

using fakes::SysfsTree;

IioChannelOptions channel(unsigned index, double mV0, double value0, double mV1, double value1) {
  IioChannelOptions c;
  c.index = index;
  c.calibration = {IioCalibrationPoint{mV0, value0}, IioCalibrationPoint{mV1, value1}};
  c.min_mV = 0.0;
  c.max_mV = 3300.0;
  return c;
}

/// dz on in_voltage0 (500 mV -> -5 mm, 2500 mV -> +5 mm), theta_x on 1 (0 -> -30, 3000 -> +30
/// deg), theta_y on 2, falling (0 -> +20, 2000 -> -20 deg).
IioSensorOptions sensors_config(const SysfsTree& tree, const std::string& device) {
  IioSensorOptions c;
  c.sysfs_root = tree.root();
  c.device = device;
  c.dz = channel(0, 500.0, -5.0, 2500.0, 5.0);
  c.theta_x = channel(1, 0.0, -30.0, 3000.0, 30.0);
  c.theta_y = channel(2, 0.0, 20.0, 2000.0, -20.0);
  return c;
}

/// A device with three raw channels and a device-wide scale of 0.5 mV per count.
void add_adc(SysfsTree& tree, unsigned n, const std::string& name) {
  tree.add_device(n, name);
  tree.set_scale(n, "0.5");
  tree.set_raw(n, 0, 2000);  // 1000 mV
  tree.set_raw(n, 1, 3000);  // 1500 mV
  tree.set_raw(n, 2, 3000);  // 1500 mV
}

std::unique_ptr<IioToolSensors> open_ok(const IioSensorOptions& c) {
  util::Result<std::unique_ptr<IioToolSensors>> result = IioToolSensors::open(c);
  if (!result.ok()) ADD_FAILURE() << "open failed: " << result.error();
  return result.ok() ? result.take() : nullptr;
}

std::string open_error(const IioSensorOptions& c) {
  util::Result<std::unique_ptr<IioToolSensors>> result = IioToolSensors::open(c);
  if (!result.ok()) return result.error();
  ADD_FAILURE() << "open succeeded where it should have failed";
  return "";
}

TEST(IioToolSensors, ChoosesDeviceByIndex) {
  SysfsTree tree;
  add_adc(tree, 0, "other");
  add_adc(tree, 1, "ads1015");
  tree.set_raw(1, 0, 3000);  // only device 1 reads 1500 mV on dz
  auto sensors = open_ok(sensors_config(tree, "1"));
  ASSERT_TRUE(sensors);
  EXPECT_EQ(sensors->device_path(), tree.root() + "/iio:device1");
  const SensorRead r = sensors->read();
  ASSERT_EQ(r.fault, SensorFault::none);
  EXPECT_EQ(r.reading.raw[0], 3000);
}

TEST(IioToolSensors, ChoosesDeviceByNameFile) {
  SysfsTree tree;
  add_adc(tree, 0, "other");
  add_adc(tree, 3, "ads1015");
  tree.set_raw(3, 0, 3000);
  auto sensors = open_ok(sensors_config(tree, "ads1015"));
  ASSERT_TRUE(sensors);
  EXPECT_EQ(sensors->device_path(), tree.root() + "/iio:device3");
  EXPECT_EQ(sensors->read().reading.raw[0], 3000);
  EXPECT_EQ(sensors->channel(SensorChannel::theta_y).raw_path,
            tree.root() + "/iio:device3/in_voltage2_raw");
}

TEST(IioToolSensors, CalibrationMapsMillivoltsToMillimetresAndDegrees) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  auto sensors = open_ok(sensors_config(tree, "0"));
  ASSERT_TRUE(sensors);
  const SensorRead r = sensors->read();
  ASSERT_EQ(r.fault, SensorFault::none);
  EXPECT_EQ(r.reading.raw[0], 2000);
  EXPECT_DOUBLE_EQ(r.reading.mV[0], 1000.0);
  // dz: -5 + (1000 - 500) * (10 / 2000) = -2.5 mm
  EXPECT_DOUBLE_EQ(r.reading.dz_mm, -2.5);
  // theta_x: -30 + 1500 * (60 / 3000) = 0 deg
  EXPECT_DOUBLE_EQ(r.reading.mV[1], 1500.0);
  EXPECT_DOUBLE_EQ(r.reading.theta_x_deg, 0.0);
  // theta_y (falling): 20 + 1500 * (-40 / 2000) = -10 deg
  EXPECT_DOUBLE_EQ(r.reading.theta_y_deg, -10.0);

  tree.set_raw(0, 0, 5000);  // 2500 mV: the upper calibration point exactly
  tree.set_raw(0, 1, 750);   // 375 mV: -30 + 375 * 0.02 = -22.5 deg
  tree.set_raw(0, 2, -100);  // signed counts are allowed: -50 mV is below min_mV = 0
  SensorRead r2 = sensors->read();
  EXPECT_EQ(r2.fault, SensorFault::out_of_range);
  EXPECT_EQ(r2.channel, SensorChannel::theta_y);
  EXPECT_EQ(r2.reading.raw[2], -100);
  EXPECT_DOUBLE_EQ(r2.reading.mV[2], -50.0);
  tree.set_raw(0, 2, 0);  // 0 mV: the lower calibration point exactly, +20 deg
  r2 = sensors->read();
  ASSERT_EQ(r2.fault, SensorFault::none);
  EXPECT_DOUBLE_EQ(r2.reading.dz_mm, 5.0);
  EXPECT_DOUBLE_EQ(r2.reading.theta_x_deg, -22.5);
  EXPECT_DOUBLE_EQ(r2.reading.theta_y_deg, 20.0);
}

TEST(IioToolSensors, ChannelScaleOverridesDeviceScaleAndOffsetsAddToRaw) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  tree.set_channel_scale(0, 1, "0.25");  // theta_x only
  tree.set_offset(0, "10");              // everybody
  tree.set_channel_offset(0, 2, "-20");  // theta_y only: replaces the 10
  auto sensors = open_ok(sensors_config(tree, "0"));
  ASSERT_TRUE(sensors);
  EXPECT_DOUBLE_EQ(sensors->channel(SensorChannel::dz).scale_mV, 0.5);
  EXPECT_DOUBLE_EQ(sensors->channel(SensorChannel::theta_x).scale_mV, 0.25);
  EXPECT_DOUBLE_EQ(sensors->channel(SensorChannel::dz).offset_counts, 10.0);
  EXPECT_DOUBLE_EQ(sensors->channel(SensorChannel::theta_y).offset_counts, -20.0);
  const SensorRead r = sensors->read();
  ASSERT_EQ(r.fault, SensorFault::none);
  EXPECT_DOUBLE_EQ(r.reading.mV[0], (2000 + 10) * 0.5);   // 1005 mV
  EXPECT_DOUBLE_EQ(r.reading.mV[1], (3000 + 10) * 0.25);  // 752.5 mV
  EXPECT_DOUBLE_EQ(r.reading.mV[2], (3000 - 20) * 0.5);   // 1490 mV
  // dz: -5 + 505 * 0.005 = -2.475 mm; theta_x: -30 + 752.5 * 0.02 = -14.95 deg;
  // theta_y: 20 - 1490 * 0.02 = -9.8 deg
  EXPECT_DOUBLE_EQ(r.reading.dz_mm, -2.475);
  EXPECT_DOUBLE_EQ(r.reading.theta_x_deg, -14.95);
  EXPECT_DOUBLE_EQ(r.reading.theta_y_deg, -9.8);
}

TEST(IioToolSensors, ChannelScaleAloneIsEnough) {
  SysfsTree tree;
  tree.add_device(0, "ads1015");
  for (unsigned k = 0; k < 3; ++k) {
    tree.set_raw(0, k, 100);
    tree.set_channel_scale(0, k, "3");
  }
  auto sensors = open_ok(sensors_config(tree, "0"));
  ASSERT_TRUE(sensors);
  EXPECT_DOUBLE_EQ(sensors->read().reading.mV[2], 300.0);
}

TEST(IioToolSensors, SeesEachAtomicReplacementOfTheRawFile) {
  // The virtual cell renames a new file over the old one each time: a reader holding the old
  // descriptor would keep seeing 2000 forever.
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  auto sensors = open_ok(sensors_config(tree, "0"));
  ASSERT_TRUE(sensors);
  for (int raw : {2000, 2100, 2200, 1900}) {
    tree.set_raw(0, 0, raw);
    const SensorRead r = sensors->read();
    ASSERT_EQ(r.fault, SensorFault::none);
    EXPECT_EQ(r.reading.raw[0], raw);
  }
}

TEST(IioToolSensors, AutomaticAccessReopensOutsideSysfs) {
  // The temporary tree is not sysfs (fstatfs), and its files are replaced by rename().
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  auto sensors = open_ok(sensors_config(tree, "0"));
  ASSERT_TRUE(sensors);
  EXPECT_EQ(sensors->file_access(), IioFileAccess::reopen);
}

TEST(IioToolSensors, PreadRereadsEachOpenFileInPlace) {
  // sysfs regenerates an attribute on each read of an open file; a tree file rewritten in place
  // (same inode) behaves the same way, and the descriptors opened at start-up see every value.
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  IioSensorOptions c = sensors_config(tree, "0");
  c.file_access = IioFileAccess::pread;
  auto sensors = open_ok(c);
  ASSERT_TRUE(sensors);
  EXPECT_EQ(sensors->file_access(), IioFileAccess::pread);
  const std::string path = tree.root() + "/" + SysfsTree::raw_file(0, 0);
  for (const char* text : {"2100\n", "19\n", "2999\n"}) {
    std::FILE* f = std::fopen(path.c_str(), "r+");  // same inode: truncated and rewritten
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(ftruncate(fileno(f), 0), 0);
    std::fputs(text, f);
    std::fclose(f);
    const SensorRead r = sensors->read();
    ASSERT_EQ(r.fault, SensorFault::none) << text;
    EXPECT_EQ(r.reading.raw[0], std::stoi(text));
  }
}

TEST(IioToolSensors, PreadOfAFileMissingAtOpenNamesTheChannel) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  tree.remove(SysfsTree::raw_file(0, 1));
  IioSensorOptions c = sensors_config(tree, "0");
  c.file_access = IioFileAccess::pread;
  const std::string error = open_error(c);
  EXPECT_NE(error.find("theta_x"), std::string::npos) << error;
  EXPECT_NE(error.find("in_voltage1_raw"), std::string::npos) << error;
}

TEST(IioToolSensors, NoDeviceWithThatName) {
  SysfsTree tree;
  add_adc(tree, 0, "foo");
  add_adc(tree, 2, "bar");
  tree.add_device(10, "baz");
  tree.remove("iio:device10/name");
  EXPECT_EQ(open_error(sensors_config(tree, "ads1015")),
            "sensors.device: no IIO device named 'ads1015' under " + tree.root() +
                " (found: iio:device0 'foo', iio:device2 'bar', iio:device10 (no name file))");
}

TEST(IioToolSensors, NoDevicesAtAll) {
  SysfsTree tree;
  EXPECT_EQ(
      open_error(sensors_config(tree, "ads1015")),
      "sensors.device: no IIO device named 'ads1015' under " + tree.root() + " (found: none)");
}

TEST(IioToolSensors, TwoDevicesWithTheSameName) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  add_adc(tree, 1, "ads1015");
  EXPECT_EQ(open_error(sensors_config(tree, "ads1015")),
            "sensors.device: 2 IIO devices named 'ads1015' under " + tree.root() +
                " (iio:device0, iio:device1); choose one by its index");
}

TEST(IioToolSensors, NoDeviceWithThatIndex) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  EXPECT_EQ(open_error(sensors_config(tree, "3")),
            "sensors.device: no IIO device 3: " + tree.root() +
                "/iio:device3: No such file or directory");
}

TEST(IioToolSensors, SysfsRootMissing) {
  SysfsTree tree;
  IioSensorOptions c = sensors_config(tree, "ads1015");
  c.sysfs_root = tree.root() + "/nowhere";
  EXPECT_EQ(open_error(c),
            "sensors.sysfs_root: " + tree.root() + "/nowhere: No such file or directory");
}

TEST(IioToolSensors, ChannelFileMissingAtOpen) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  IioSensorOptions c = sensors_config(tree, "0");
  c.theta_x.index = 5;
  EXPECT_EQ(open_error(c), "sensors.channels.theta_x: " + tree.root() +
                               "/iio:device0/in_voltage5_raw: No such file or directory");
}

TEST(IioToolSensors, AChannelIndexBeyondWhatIioNumbersIsRefusedBeforeAnyFile) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  IioSensorOptions c = sensors_config(tree, "0");
  c.theta_y.index = max_iio_channel + 1u;
  EXPECT_EQ(open_error(c), "sensors.channels.theta_y.index: 2147483648; allowed: 0 .. 2147483647");
  // The highest index is a file name like any other.
  c.theta_y.index = max_iio_channel;
  EXPECT_EQ(open_error(c), "sensors.channels.theta_y: " + tree.root() +
                               "/iio:device0/in_voltage2147483647_raw: No such file or directory");
}

TEST(IioToolSensors, ScaleMissing) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  tree.remove("iio:device0/in_voltage_scale");
  tree.set_channel_scale(0, 0, "0.5");  // dz has its own; theta_x has none
  EXPECT_EQ(open_error(sensors_config(tree, "0")),
            "sensors.channels.theta_x: " + tree.root() +
                "/iio:device0: neither in_voltage1_scale nor in_voltage_scale exists (one is "
                "required: millivolts per count)");
}

TEST(IioToolSensors, ScaleNotANumber) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  tree.set_scale(0, "half");
  EXPECT_EQ(open_error(sensors_config(tree, "0")),
            "sensors.channels.dz: " + tree.root() +
                "/iio:device0/in_voltage_scale: 'half' is not a number (expected millivolts per "
                "count, e.g. 0.805664062)");
}

TEST(IioToolSensors, ScaleNotPositive) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  tree.set_channel_scale(0, 2, "0");
  EXPECT_EQ(open_error(sensors_config(tree, "0")),
            "sensors.channels.theta_y: " + tree.root() +
                "/iio:device0: scale 0 mV per count is not positive");
}

TEST(IioToolSensors, OffsetNotANumber) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  tree.set_channel_offset(0, 1, "12x");
  EXPECT_EQ(open_error(sensors_config(tree, "0")),
            "sensors.channels.theta_x: " + tree.root() +
                "/iio:device0/in_voltage1_offset: '12x' is not a number (expected counts added "
                "to raw, e.g. 0 or -512)");
}

TEST(IioToolSensors, CalibrationPointsAtTheSameMillivolts) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  IioSensorOptions c = sensors_config(tree, "0");
  c.dz = channel(0, 1650.0, -5.0, 1650.0, 5.0);
  EXPECT_EQ(open_error(c),
            "sensors.channels.dz.calibration: both points are at 1650 mV; two different "
            "millivolt values are needed for a linear map");
}

TEST(IioToolSensors, FileThatVanishesIsUnreadableAndComesBack) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  auto sensors = open_ok(sensors_config(tree, "0"));
  ASSERT_TRUE(sensors);
  tree.remove(SysfsTree::raw_file(0, 1));
  const SensorRead r = sensors->read();
  EXPECT_EQ(r.fault, SensorFault::unreadable);
  EXPECT_EQ(r.channel, SensorChannel::theta_x);
  EXPECT_STREQ(to_string(r.fault), "unreadable");
  // The io layer does not latch: once the file is back the reading is good again (the
  // supervisor decides whether the fault stays latched).
  tree.set_raw(0, 1, 3000);
  EXPECT_EQ(sensors->read().fault, SensorFault::none);
}

struct BadContent {
  const char* text;
  const char* why;
};

class UnparsableRaw : public ::testing::TestWithParam<BadContent> {};

TEST_P(UnparsableRaw, IsAFaultOnThatChannel) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  auto sensors = open_ok(sensors_config(tree, "0"));
  ASSERT_TRUE(sensors);
  tree.write(SysfsTree::raw_file(0, 2), GetParam().text);
  const SensorRead r = sensors->read();
  EXPECT_EQ(r.fault, SensorFault::unparsable) << GetParam().why;
  EXPECT_EQ(r.channel, SensorChannel::theta_y) << GetParam().why;
}

INSTANTIATE_TEST_SUITE_P(
    Contents, UnparsableRaw,
    ::testing::Values(BadContent{"", "empty file"}, BadContent{"\n", "newline only"},
                      BadContent{"12a\n", "trailing garbage"}, BadContent{"abc\n", "not a number"},
                      BadContent{" 12\n", "leading space"}, BadContent{"12\n\n", "two newlines"},
                      BadContent{"+12\n", "explicit plus"}, BadContent{"1.5\n", "not an integer"},
                      BadContent{"99999999999\n", "beyond int32"},
                      BadContent{"1234567890123456789012345678\n", "longer than the buffer"}));

TEST(IioToolSensors, RawWithoutNewlineIsAccepted) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  auto sensors = open_ok(sensors_config(tree, "0"));
  ASSERT_TRUE(sensors);
  tree.write(SysfsTree::raw_file(0, 0), "2200");
  const SensorRead r = sensors->read();
  ASSERT_EQ(r.fault, SensorFault::none);
  EXPECT_EQ(r.reading.raw[0], 2200);
}

TEST(IioToolSensors, OutOfElectricalRangeIsAFaultAndTheLimitsThemselvesAreNot) {
  SysfsTree tree;
  add_adc(tree, 0, "ads1015");
  IioSensorOptions c = sensors_config(tree, "0");
  c.dz.min_mV = 100.0;
  c.dz.max_mV = 3000.0;
  auto sensors = open_ok(c);
  ASSERT_TRUE(sensors);

  tree.set_raw(0, 0, 6000);  // exactly 3000 mV
  EXPECT_EQ(sensors->read().fault, SensorFault::none);
  tree.set_raw(0, 0, 6001);  // 3000.5 mV
  SensorRead r = sensors->read();
  EXPECT_EQ(r.fault, SensorFault::out_of_range);
  EXPECT_EQ(r.channel, SensorChannel::dz);
  EXPECT_DOUBLE_EQ(r.reading.mV[0], 3000.5);

  tree.set_raw(0, 0, 200);  // exactly 100 mV
  EXPECT_EQ(sensors->read().fault, SensorFault::none);
  tree.set_raw(0, 0, 199);  // 99.5 mV
  r = sensors->read();
  EXPECT_EQ(r.fault, SensorFault::out_of_range);
  EXPECT_EQ(r.channel, SensorChannel::dz);
}

}  // namespace
}  // namespace contourd::io
