#include "contourd/io/iio_tool_sensors.hpp"

#include <fcntl.h>
#include <linux/magic.h>
#include <sys/vfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <system_error>
#include <utility>
#include <vector>

namespace contourd::io {
namespace {

namespace fs = std::filesystem;

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

/// Reads a small sysfs attribute whole (start-up only). nullopt with errno set on failure.
std::optional<std::string> read_small_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::string text;
  char buf[256];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      errno = err;
      return std::nullopt;
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > 4096) break;  // sysfs attributes are one short line
  }
  ::close(fd);
  return text;
}

std::string strip_newline(std::string s) {
  if (!s.empty() && s.back() == '\n') s.pop_back();
  return s;
}

/// The integer an IIO raw attribute holds: optional '-', digits, optional one '\n', nothing else.
bool parse_raw(const char* text, std::size_t length, std::int32_t& out) {
  if (length > 0 && text[length - 1] == '\n') --length;
  if (length == 0) return false;
  const auto [end, ec] = std::from_chars(text, text + length, out);
  return ec == std::errc{} && end == text + length;
}

std::optional<double> parse_number(const std::string& text) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc{} || end != text.data() + text.size() ||
      !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

/// Shortest form for messages (1650, 0.5), not std::to_string's fixed six decimals.
std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// iio:deviceN entries under the root, by N.
util::Result<std::vector<std::pair<unsigned long, std::string>>> list_devices(
    const std::string& root) {
  std::error_code ec;
  fs::directory_iterator it(root, ec);
  if (ec) return util::fail("sensors.sysfs_root: " + root + ": " + ec.message());
  std::vector<std::pair<unsigned long, std::string>> devices;
  const std::string prefix = "iio:device";
  // increment(ec), not a range-for: its operator++ would throw on a read error.
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) return util::fail("sensors.sysfs_root: " + root + ": " + ec.message());
    const fs::directory_entry& entry = *it;
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    unsigned long n = 0;
    const auto [end, parse_ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (digits.empty() || parse_ec != std::errc{} || end != digits.data() + digits.size()) continue;
    if (!entry.is_directory(ec)) continue;  // follows the symlinks real sysfs uses
    devices.emplace_back(n, name);
  }
  std::sort(devices.begin(), devices.end());
  return devices;
}

/// The device directory chosen by `device`: an index N, or the content of its `name` file.
/// Fails when there is no such device (or more than one by that name).
util::Result<std::string> find_device(const IioSensorOptions& config) {
  const std::string& root = config.sysfs_root;
  if (all_digits(config.device)) {
    std::string path = root + "/iio:device" + config.device;
    std::error_code ec;
    if (fs::is_directory(path, ec)) return path;
    const std::string why =
        ec ? ec.message() : (fs::exists(path) ? "not a directory" : errno_text(ENOENT));
    return util::fail("sensors.device: no IIO device " + config.device + ": " + path + ": " + why);
  }

  const auto listed = list_devices(root);
  if (!listed.ok()) return util::fail(listed.error());
  std::vector<std::string> matches;
  std::string found;
  for (const auto& [n, dir] : listed.value()) {
    const auto name = read_small_file(root + "/" + dir + "/name");
    if (!found.empty()) found += ", ";
    found += name ? dir + " '" + strip_newline(*name) + "'" : dir + " (no name file)";
    if (name && strip_newline(*name) == config.device) matches.push_back(dir);
  }
  if (matches.size() == 1) return root + "/" + matches[0];
  if (matches.empty()) {
    return util::fail("sensors.device: no IIO device named '" + config.device + "' under " + root +
                      " (found: " + (found.empty() ? "none" : found) + ")");
  }
  std::string which;
  for (const std::string& m : matches) which += (which.empty() ? "" : ", ") + m;
  return util::fail("sensors.device: " + std::to_string(matches.size()) + " IIO devices named '" +
                    config.device + "' under " + root + " (" + which +
                    "); choose one by its index");
}

/// A per-channel attribute (in_voltageK_<attr>) overrides the device-wide one (in_voltage_<attr>).
/// nullopt when neither exists; fails when one exists but is unreadable or not a number.
util::Result<std::optional<double>> read_channel_attribute(const std::string& device_path,
                                                           const std::string& key, unsigned index,
                                                           const char* attr, const char* expected) {
  const std::string candidates[2] = {
      device_path + "/in_voltage" + std::to_string(index) + "_" + attr,
      device_path + "/in_voltage_" + attr};
  for (const std::string& path : candidates) {
    const auto text = read_small_file(path);
    if (!text) {
      if (errno == ENOENT) continue;
      return util::fail(key + ": " + path + ": " + errno_text(errno));
    }
    const auto value = parse_number(strip_newline(*text));
    if (!value) {
      return util::fail(key + ": " + path + ": '" + strip_newline(*text) +
                        "' is not a number (expected " + expected + ")");
    }
    return std::optional<double>(*value);
  }
  return std::optional<double>();
}

util::Result<IioChannel> open_channel(int dir_fd, const std::string& device_path, const char* name,
                                      const IioChannelOptions& config) {
  const std::string key = std::string("sensors.channels.") + name;
  if (config.index > max_iio_channel) {
    return util::fail(key + ".index: " + std::to_string(config.index) + "; allowed: 0 .. " +
                      std::to_string(max_iio_channel));
  }
  IioChannel ch;
  ch.index = config.index;
  std::snprintf(ch.raw_name.data(), ch.raw_name.size(), "in_voltage%u_raw", config.index);
  ch.raw_path = device_path + "/" + ch.raw_name.data();

  const int fd = ::openat(dir_fd, ch.raw_name.data(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return util::fail(key + ": " + ch.raw_path + ": " + errno_text(errno));
  char probe[32];
  const ssize_t n = ::read(fd, probe, sizeof probe);
  const int read_errno = errno;
  ::close(fd);
  if (n < 0) return util::fail(key + ": " + ch.raw_path + ": " + errno_text(read_errno));

  const auto scale = read_channel_attribute(device_path, key, config.index, "scale",
                                            "millivolts per count, e.g. 0.805664062");
  if (!scale.ok()) return util::fail(scale.error());
  const std::optional<double>& scale_value = scale.value();
  if (!scale_value) {
    return util::fail(key + ": " + device_path + ": neither in_voltage" +
                      std::to_string(config.index) +
                      "_scale nor in_voltage_scale exists (one is required: millivolts per count)");
  }
  if (!(*scale_value > 0.0)) {
    return util::fail(key + ": " + device_path + ": scale " + format_number(*scale_value) +
                      " mV per count is not positive");
  }
  ch.scale_mV = *scale_value;

  const auto offset = read_channel_attribute(device_path, key, config.index, "offset",
                                             "counts added to raw, e.g. 0 or -512");
  if (!offset.ok()) return util::fail(offset.error());
  ch.offset_counts = offset.value().value_or(0.0);

  const IioCalibrationPoint& p0 = config.calibration[0];
  const IioCalibrationPoint& p1 = config.calibration[1];
  if (!(p1.mV != p0.mV)) {
    return util::fail(key + ".calibration: both points are at " + format_number(p0.mV) +
                      " mV; two different millivolt values are needed for a linear map");
  }
  ch.cal_mV0 = p0.mV;
  ch.cal_value0 = p0.value;
  ch.cal_slope_per_mV = (p1.value - p0.value) / (p1.mV - p0.mV);
  ch.min_mV = config.min_mV;
  ch.max_mV = config.max_mV;
  return ch;
}

/// `automatic` decided by the file system of the device directory.
IioFileAccess resolve_access(IioFileAccess wanted, int dir_fd) {
  if (wanted != IioFileAccess::automatic) return wanted;
  struct statfs info {};
  if (::fstatfs(dir_fd, &info) == 0 && info.f_type == SYSFS_MAGIC) return IioFileAccess::pread;
  return IioFileAccess::reopen;
}

}  // namespace

util::Result<std::unique_ptr<IioToolSensors>> IioToolSensors::open(const IioSensorOptions& config) {
  util::Result<std::string> found = find_device(config);
  if (!found.ok()) return util::fail(found.error());
  std::string device_path = found.take();

  const int dir_fd = ::open(device_path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd < 0) return util::fail("sensors.device: " + device_path + ": " + errno_text(errno));

  const std::pair<const char*, const IioChannelOptions*> wanted[3] = {
      {channel_name(SensorChannel::dz), &config.dz},
      {channel_name(SensorChannel::theta_x), &config.theta_x},
      {channel_name(SensorChannel::theta_y), &config.theta_y}};
  std::array<IioChannel, 3> channels;
  std::array<int, 3> raw_fds{-1, -1, -1};
  const auto close_all = [&] {
    for (int fd : raw_fds) {
      if (fd >= 0) ::close(fd);
    }
    ::close(dir_fd);
  };
  const IioFileAccess access = resolve_access(config.file_access, dir_fd);
  for (std::size_t i = 0; i < 3; ++i) {
    util::Result<IioChannel> ch =
        open_channel(dir_fd, device_path, wanted[i].first, *wanted[i].second);
    if (!ch.ok()) {
      close_all();
      return util::fail(ch.error());
    }
    channels[i] = ch.take();
    if (access == IioFileAccess::pread) {
      raw_fds[i] = ::openat(dir_fd, channels[i].raw_name.data(), O_RDONLY | O_CLOEXEC);
      if (raw_fds[i] < 0) {
        const std::string message = std::string("sensors.channels.") + wanted[i].first + ": " +
                                    channels[i].raw_path + ": " + errno_text(errno);
        close_all();
        return util::fail(message);
      }
    }
  }
  return std::unique_ptr<IioToolSensors>(
      new IioToolSensors(std::move(device_path), dir_fd, std::move(channels), access, raw_fds));
}

IioToolSensors::IioToolSensors(std::string device_path, int dir_fd,
                               std::array<IioChannel, 3> channels, IioFileAccess access,
                               std::array<int, 3> raw_fds)
    : device_path_(std::move(device_path)),
      dir_fd_(dir_fd),
      channels_(std::move(channels)),
      access_(access),
      raw_fds_(raw_fds) {}

IioToolSensors::~IioToolSensors() {
  for (int fd : raw_fds_) {
    if (fd >= 0) ::close(fd);
  }
  if (dir_fd_ >= 0) ::close(dir_fd_);
}

long IioToolSensors::read_raw_text(std::size_t channel, char* text, std::size_t size) const {
  if (access_ == IioFileAccess::pread) {
    // sysfs regenerates an attribute's text on every read from offset 0 of an open file.
    ssize_t n = -1;
    for (int attempt = 0; attempt < 3 && n < 0; ++attempt) {
      n = ::pread(raw_fds_[channel], text, size, 0);
      if (n < 0 && errno != EINTR) break;
    }
    return n;
  }
  // Opened afresh, relative to the device directory's descriptor: the virtual cell (like any
  // writer that updates files safely) replaces each value file with rename(), and a descriptor
  // kept open would go on reading the old, unlinked inode. openat also avoids a path walk from /
  // and needs no string building.
  int fd = -1;
  for (int attempt = 0; attempt < 3 && fd < 0; ++attempt) {
    fd = ::openat(dir_fd_, channels_[channel].raw_name.data(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 && errno != EINTR) break;
  }
  if (fd < 0) return -1;
  ssize_t n = -1;
  for (int attempt = 0; attempt < 3 && n < 0; ++attempt) {
    n = ::read(fd, text, size);
    if (n < 0 && errno != EINTR) break;
  }
  const int read_errno = errno;
  ::close(fd);
  errno = read_errno;
  return n;
}

SensorRead IioToolSensors::read() {
  SensorRead out;
  double values[3] = {};
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const IioChannel& ch = channels_[i];
    out.channel = static_cast<SensorChannel>(i);

    // An int32 with its newline fits in 12 bytes; a fuller buffer means the content is not one.
    char text[24];
    const long n = read_raw_text(i, text, sizeof text);
    if (n < 0) {
      out.fault = SensorFault::unreadable;
      return out;
    }
    std::int32_t raw = 0;
    if (static_cast<std::size_t>(n) == sizeof text ||
        !parse_raw(text, static_cast<std::size_t>(n), raw)) {
      out.fault = SensorFault::unparsable;
      return out;
    }

    const double mV = (static_cast<double>(raw) + ch.offset_counts) * ch.scale_mV;
    out.reading.raw[i] = raw;
    out.reading.mV[i] = mV;
    if (mV < ch.min_mV || mV > ch.max_mV) {
      out.fault = SensorFault::out_of_range;
      return out;
    }
    values[i] = ch.cal_value0 + (mV - ch.cal_mV0) * ch.cal_slope_per_mV;
  }
  out.channel = SensorChannel::dz;
  out.reading.dz_mm = values[0];
  out.reading.theta_x_deg = values[1];
  out.reading.theta_y_deg = values[2];
  return out;
}

}  // namespace contourd::io
