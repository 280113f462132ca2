#pragma once
// One daemon per cell (service.lock_file): an exclusive flock(2) on a file held for the life of
// the process, so that a second contourd (say, started by hand while the service runs) refuses
// to start and names the one running. The kernel drops the lock when the holder exits, however
// it exits; the file's content (pid, config, start time) is only there to be named.
#include <string>
#include <utility>

#include "contourd/util/result.hpp"

namespace contourd::daemon {

class InstanceLock {
 public:
  /// Takes the lock at `path` (creating its directory if missing), or fails: "another contourd
  /// is running on this cell (pid 1234, --config /etc/..., since ...); ...".
  static util::Result<InstanceLock> acquire(const std::string& path,
                                            const std::string& config_path);

  InstanceLock(InstanceLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  InstanceLock& operator=(InstanceLock&& other) noexcept {
    std::swap(fd_, other.fd_);
    return *this;
  }
  InstanceLock(const InstanceLock&) = delete;
  InstanceLock& operator=(const InstanceLock&) = delete;
  ~InstanceLock();

 private:
  explicit InstanceLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace contourd::daemon
