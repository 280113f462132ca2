#include "contourd/runtime/realtime.hpp"

#include <fcntl.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string_view>
#include "contourd/util/sanitizers.hpp"

namespace contourd::runtime {
namespace {

// Touch this much stack once so the cycle never takes a page fault growing it.
constexpr std::size_t prefault_stack_bytes = 512 * 1024;

__attribute__((noinline)) void prefault_stack() {
  unsigned char stack[prefault_stack_bytes];
  for (std::size_t i = 0; i < prefault_stack_bytes; i += 4096) {
    *static_cast<volatile unsigned char*>(&stack[i]) = 0;
  }
}

std::string errno_text(int err) { return std::strerror(err); }

// mlockall with MCL_ONFAULT, then every present mapping locked and populated except the code
// and data of shared objects outside cycle_libraries. Mappings made later (none in the cycle)
// are locked as they are touched.
int lock_memory_for_the_cycle() {
#if defined(CONTOURD_ASAN) || defined(CONTOURD_TSAN)
  // A sanitizer's shadow memory is terabytes of reserved anonymous mappings: populating them
  // would exhaust the machine. Sanitizer builds run unlocked.
  return EOPNOTSUPP;
#else
  if (mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) != 0) return errno;
  std::FILE* maps = std::fopen("/proc/self/maps", "re");
  if (maps == nullptr) return errno;
  char line[4096];
  int err = 0;
  while (std::fgets(line, sizeof line, maps) != nullptr) {
    unsigned long start = 0;
    unsigned long end = 0;
    char perms[5] = {};
    int path_at = 0;
    if (std::sscanf(line, "%lx-%lx %4s %*s %*s %*s %n", &start, &end, perms, &path_at) < 3) {
      continue;
    }
    std::string_view path(line + path_at);
    while (!path.empty() && (path.back() == '\n' || path.back() == ' ')) path.remove_suffix(1);
    if (path.rfind("[v", 0) == 0) continue;  // [vdso], [vvar], [vsyscall]: kernel pages
    if (perms[0] != 'r' && perms[1] != 'w' && perms[2] != 'x') continue;  // guard pages
    const bool shared_object = path.find(".so") != std::string_view::npos;
    if (shared_object && !is_cycle_library(path)) continue;
    if (mlock(reinterpret_cast<void*>(start), end - start) != 0 && err == 0) err = errno;
  }
  std::fclose(maps);
  return err;
#endif
}

// The open PM QoS request: the kernel honours it while this descriptor stays open.
int pm_qos_fd = -1;

}  // namespace

bool is_cycle_library(std::string_view path) {
  const std::size_t slash = path.rfind('/');
  const std::string_view file = slash == std::string_view::npos ? path : path.substr(slash + 1);
  for (std::string_view prefix : cycle_libraries) {
    if (file.substr(0, prefix.size()) == prefix) return true;
  }
  return false;
}

std::vector<std::string> prepare_process_memory() {
  std::vector<std::string> warnings;
  pthread_attr_t attr;
  int err = pthread_attr_init(&attr);
  if (err == 0) err = pthread_attr_setstacksize(&attr, helper_thread_stack_bytes);
  if (err == 0) err = pthread_setattr_default_np(&attr);
  pthread_attr_destroy(&attr);
  if (err != 0) {
    warnings.push_back("helper threads keep the default stack size (" + errno_text(err) + ")");
  }
  if (mallopt(M_ARENA_MAX, malloc_arenas) != 1) {
    warnings.push_back("malloc arenas not bounded (mallopt M_ARENA_MAX refused)");
  }
  return warnings;
}

void release_realtime() {
  if (pm_qos_fd >= 0) ::close(pm_qos_fd);
  pm_qos_fd = -1;
}

RealtimeReport apply_realtime(const config::RealtimeConfig& rt, const char* pm_qos_device) {
  RealtimeReport report;
  if (rt.cpu_dma_latency_us >= 0) {
    // Idle CPUs in deep C-states (or, in a VM, halted vCPUs) take tens to hundreds of us to
    // wake: this request keeps them within the bound while the daemon runs (as cyclictest does).
    release_realtime();
    const std::int32_t us = rt.cpu_dma_latency_us;
    const int fd = ::open(pm_qos_device, O_WRONLY | O_CLOEXEC);
    if (fd >= 0 && ::write(fd, &us, sizeof us) == static_cast<ssize_t>(sizeof us)) {
      pm_qos_fd = fd;
      report.pm_qos = true;
    } else {
      const int err = errno;
      if (fd >= 0) ::close(fd);
      report.warnings.push_back("realtime.cpu_dma_latency_us: cannot hold " +
                                std::string(pm_qos_device) + " at " + std::to_string(us) + " us (" +
                                errno_text(err) + "); idle CPUs may wake slowly");
    }
  }
  if (rt.lock_memory) {
    if (const int err = lock_memory_for_the_cycle(); err == 0) {
      report.memory_locked = true;
    } else {
      report.warnings.push_back("realtime.lock_memory: cannot lock memory (" + errno_text(err) +
                                "); running with pageable memory");
    }
    prefault_stack();
  }
  if (rt.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(rt.cpu, &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (err == 0) {
      report.affinity = true;
    } else {
      report.warnings.push_back("realtime.cpu: cannot pin the cycle to CPU " +
                                std::to_string(rt.cpu) + " (" + errno_text(err) + ")");
    }
  }
  if (rt.sched_fifo) {
    sched_param param{};
    param.sched_priority = rt.priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (err == 0) {
      report.sched_fifo = true;
    } else {
      report.warnings.push_back("realtime.sched_fifo: SCHED_FIFO priority " +
                                std::to_string(rt.priority) + " not permitted (" + errno_text(err) +
                                "); running with normal scheduling");
    }
  }
  return report;
}

}  // namespace contourd::runtime
