#include "instance_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <system_error>

namespace contourd::daemon {
namespace {

std::string read_holder(int fd) {
  char buf[512];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return {};
  std::string text(buf, static_cast<std::size_t>(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  std::string joined;  // "pid 1234\nconfig ..." -> "pid 1234, config ..."
  for (const char c : text) joined += c == '\n' ? std::string(", ") : std::string(1, c);
  return joined;
}

}  // namespace

util::Result<InstanceLock> InstanceLock::acquire(const std::string& path,
                                                 const std::string& config_path) {
  const std::string where = "service.lock_file " + path + ": ";
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return util::fail(where + "cannot create " + dir.string() + ": " + ec.message());
  int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  // Another user's lock file (the service's, for someone starting one by hand): a read-only
  // descriptor still takes part in flock, so the running daemon can be named.
  const bool read_only = fd < 0 && errno == EACCES;
  if (read_only) fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return util::fail(where + "cannot open: " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    std::string error;
    if (e == EWOULDBLOCK) {
      const std::string holder = read_holder(fd);
      error = "another contourd is running on this cell (" +
              (holder.empty() ? std::string("its details are not readable") : holder) +
              "); it holds " + path +
              " (service.lock_file). Stop it first (systemctl stop contourd, or SIGTERM to its "
              "pid); one daemon per cell";
    } else {
      error = where + "cannot lock: " + std::strerror(e);
    }
    ::close(fd);
    return util::fail(std::move(error));
  }
  if (read_only) {
    ::close(fd);
    return util::fail(where + "cannot open for writing: " + std::strerror(EACCES) +
                      " (it belongs to another user; no contourd holds it now)");
  }
  char started[32] = "?";
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  if (::gmtime_r(&now, &tm) != nullptr) std::strftime(started, sizeof started, "%FT%TZ", &tm);
  char cwd[512] = "?";
  if (::getcwd(cwd, sizeof cwd) == nullptr) std::strcpy(cwd, "?");
  const std::string text = "pid " + std::to_string(::getpid()) + "\nconfig " +
                           std::filesystem::absolute(config_path, ec).string() +
                           "\nworking directory " + cwd + "\nsince " + started + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) < 0) {
    std::string error = where + "cannot write: " + std::strerror(errno);
    ::close(fd);
    return util::fail(std::move(error));
  }
  return InstanceLock(fd);
}

InstanceLock::~InstanceLock() {
  // The file stays: removing it would let a third instance lock a new file while a second one
  // still waits on the old one. Closing releases the lock.
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace contourd::daemon
