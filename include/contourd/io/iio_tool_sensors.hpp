#pragma once
// ToolSensors over Linux IIO sysfs: three in_voltageK_raw channels of one ADC device, converted to
// millivolts with the device's scale and offset, then to dz mm / theta deg by a two-point linear
// calibration per channel. Every path is resolved and checked once at start-up (open); read() is
// the cycle-time part: a fixed number of bounded syscalls, no allocation.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "contourd/io/tool_sensors.hpp"
#include "contourd/util/result.hpp"

namespace contourd::io {

struct IioCalibrationPoint {
  double mV = 0.0;     ///< electrical input, millivolts
  double value = 0.0;  ///< physical value at that input (mm for dz, deg for the angles)
  bool operator==(const IioCalibrationPoint&) const = default;
};

/// The highest channel index K of in_voltageK_raw: the kernel numbers an IIO device's channels
/// with an int (struct iio_chan_spec's `channel`) and names their files after it.
inline constexpr unsigned max_iio_channel = std::numeric_limits<int>::max();

/// One potentiometer as configured (`sensors.channels.<name>`).
struct IioChannelOptions {
  unsigned index = 0;                                ///< K of in_voltageK_raw, 0 .. max_iio_channel
  std::array<IioCalibrationPoint, 2> calibration{};  ///< two points, linear map mV -> value
  double min_mV = 0.0;  ///< electrical range: readings outside it are faults
  double max_mV = 3300.0;
  bool operator==(const IioChannelOptions&) const = default;
};

/// How read() gets each raw value (`sensors.file_access`).
enum class IioFileAccess : std::uint8_t {
  automatic,  ///< pread on a real sysfs (fstatfs: SYSFS_MAGIC), reopen on any other file system
  pread,      ///< each raw file opened once, then one pread per value: sysfs rereads in place
  reopen,     ///< open, read, close per value: a tree whose files are replaced by rename()
};

/// The tool's ADC (`sensors.*` in config/contourd.yaml).
struct IioSensorOptions {
  std::string sysfs_root = "/sys/bus/iio/devices";
  std::string device = "0";  ///< IIO device: its `name` file's content, or the index N
  IioChannelOptions dz;
  IioChannelOptions theta_x;
  IioChannelOptions theta_y;
  IioFileAccess file_access = IioFileAccess::automatic;
  bool operator==(const IioSensorOptions&) const = default;
};

/// One potentiometer channel as resolved at start-up.
struct IioChannel {
  unsigned index = 0;               ///< K of in_voltageK_raw
  std::array<char, 32> raw_name{};  ///< "in_voltageK_raw", relative to the device directory
  std::string raw_path;             ///< full path of the raw file, for fault messages
  double scale_mV = 0.0;            ///< mV per count (in_voltageK_scale, else in_voltage_scale)
  double offset_counts = 0.0;       ///< added to raw before scaling (in_voltageK_offset, else
                                    ///< in_voltage_offset, else 0)
  double min_mV = 0.0;              ///< electrical range; outside it a reading is a fault
  double max_mV = 0.0;
  double cal_mV0 = 0.0;  ///< value = cal_value0 + (mV - cal_mV0) * cal_slope_per_mV
  double cal_value0 = 0.0;
  double cal_slope_per_mV = 0.0;
};

class IioToolSensors final : public ToolSensors {
 public:
  /// The sensors, or one message naming the config key, the path and what was expected.
  static util::Result<std::unique_ptr<IioToolSensors>> open(const IioSensorOptions& options);

  ~IioToolSensors() override;
  IioToolSensors(const IioToolSensors&) = delete;
  IioToolSensors& operator=(const IioToolSensors&) = delete;

  /// Reads dz, theta_x, theta_y in that order; stops at the first faulty channel (its raw and mV
  /// are filled when they could be read).
  SensorRead read() override;

  const std::string& device_path() const { return device_path_; }
  /// What `automatic` resolved to (never `automatic`).
  IioFileAccess file_access() const { return access_; }
  const IioChannel& channel(SensorChannel c) const {
    return channels_[static_cast<std::size_t>(c)];
  }

 private:
  IioToolSensors(std::string device_path, int dir_fd, std::array<IioChannel, 3> channels,
                 IioFileAccess access, std::array<int, 3> raw_fds);
  /// The raw value's text, its length, or -1 (errno kept) when it cannot be read.
  long read_raw_text(std::size_t channel, char* text, std::size_t size) const;

  std::string device_path_;
  int dir_fd_ = -1;  ///< the device directory, open for the process lifetime
  std::array<IioChannel, 3> channels_;
  IioFileAccess access_ = IioFileAccess::reopen;
  std::array<int, 3> raw_fds_{-1, -1, -1};  ///< open raw files (pread), else -1
};

}  // namespace contourd::io
