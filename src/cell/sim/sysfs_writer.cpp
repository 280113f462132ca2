#include "contourd/cell/sim/sysfs_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace contourd::cell {

util::Result<std::unique_ptr<SysfsWriter>> SysfsWriter::create(const std::string& root,
                                                               const SensorParams& params) {
  const std::string dir = root + "/iio:device0";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return util::fail("cannot create the sensor directory " + dir + ": " + ec.message());
  std::unique_ptr<SysfsWriter> w(new SysfsWriter(dir));
  w->dir_fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (w->dir_fd_ < 0) {
    return util::fail("cannot open the sensor directory " + dir + ": " + std::strerror(errno));
  }
  const unsigned index[3] = {params.dz.index, params.theta_x.index, params.theta_y.index};
  for (std::size_t k = 0; k < 3; ++k) {
    std::snprintf(w->raw_names_[k].data(), w->raw_names_[k].size(), "in_voltage%u_raw", index[k]);
    std::snprintf(w->tmp_names_[k].data(), w->tmp_names_[k].size(), ".in_voltage%u_raw.tmp",
                  index[k]);
  }
  const std::string name = std::string(adc_device_name) + "\n";
  char scale[64];
  const int n = std::snprintf(scale, sizeof scale, "%.9f\n", params.scale_mV());
  if (!w->replace("name", ".name.tmp", name.c_str(), name.size()) ||
      !w->replace("in_voltage_scale", ".in_voltage_scale.tmp", scale,
                  static_cast<std::size_t>(n))) {
    return util::fail("cannot write the sensor files in " + dir + ": " + w->last_error());
  }
  return w;
}

SysfsWriter::~SysfsWriter() {
  if (dir_fd_ >= 0) ::close(dir_fd_);
}

bool SysfsWriter::replace(const char* name, const char* tmp_name, const char* text,
                          std::size_t size) {
  const int fd = ::openat(dir_fd_, tmp_name, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  bool ok = fd >= 0;
  if (ok) {
    ok = ::write(fd, text, size) == static_cast<ssize_t>(size);
    ok = (::close(fd) == 0) && ok;
  }
  ok = ok && ::renameat(dir_fd_, tmp_name, dir_fd_, name) == 0;
  if (!ok) last_error_ = std::string(name) + ": " + std::strerror(errno);
  return ok;
}

bool SysfsWriter::write(const AdcCounts& counts) {
  bool ok = true;
  for (std::size_t k = 0; k < 3; ++k) {
    char text[16];
    const int n = std::snprintf(text, sizeof text, "%d\n", counts.raw[k]);
    ok = replace(raw_names_[k].data(), tmp_names_[k].data(), text, static_cast<std::size_t>(n)) &&
         ok;
  }
  return ok;
}

}  // namespace contourd::cell
