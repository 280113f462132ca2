#pragma once
// The tool's ADC as a Linux IIO sysfs tree under a directory of the caller's choice, laid out as
// the daemon's IIO reader expects:
//   <root>/iio:device0/name              "contour-cell-adc"
//   <root>/iio:device0/in_voltage_scale  mV per count, e.g. "0.805664062"
//   <root>/iio:device0/in_voltageK_raw   counts of channel K (dz, theta_x, theta_y per config)
// Every file is replaced atomically (written as a temporary beside it, then renamed), so a reader
// sees the old or the new content, never a partial one. write() uses fixed buffers and a handful
// of syscalls per file: no allocation.
#include <array>
#include <memory>
#include <string>

#include "contourd/cell/sim/adc.hpp"
#include "contourd/cell/sim/cell_params.hpp"
#include "contourd/util/result.hpp"

namespace contourd::cell {

inline constexpr const char* adc_device_name = "contour-cell-adc";

class SysfsWriter {
 public:
  /// Creates <root>/iio:device0 (and root) and writes name and scale.
  static util::Result<std::unique_ptr<SysfsWriter>> create(const std::string& root,
                                                           const SensorParams& params);
  ~SysfsWriter();
  SysfsWriter(const SysfsWriter&) = delete;
  SysfsWriter& operator=(const SysfsWriter&) = delete;

  /// Replaces the three raw files; false (and last_error()) when the file system refused.
  bool write(const AdcCounts& counts);
  const std::string& device_dir() const { return device_dir_; }
  const std::string& last_error() const { return last_error_; }

 private:
  explicit SysfsWriter(std::string device_dir) : device_dir_(std::move(device_dir)) {}
  bool replace(const char* name, const char* tmp_name, const char* text, std::size_t size);

  std::string device_dir_;
  int dir_fd_ = -1;
  std::array<std::array<char, 32>, 3> raw_names_{};
  std::array<std::array<char, 40>, 3> tmp_names_{};
  std::string last_error_;
};

}  // namespace contourd::cell
