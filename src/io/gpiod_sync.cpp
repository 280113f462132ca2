#include "contourd/io/gpiod_sync.hpp"

#include <gpiod.h>

#include <cerrno>
#include <system_error>

namespace contourd::io {
namespace {

constexpr const char* consumer = "contourd";
// The kernel keeps at most 16 line events per request (GPIO uAPI v1), and libgpiod 1.6 reads them
// into a stack buffer of that size, so one read takes everything pending.
constexpr unsigned max_events = 16;

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

// Static texts (a SyncEvent carries no allocated string): the cases a cell meets, then the rest.
const char* wait_error(int err) {
  switch (err) {
    case ENODEV:
      return "gpio: waiting for a line event failed: the GPIO chip is gone (No such device)";
    case EBADF:
      return "gpio: waiting for a line event failed: the line's descriptor is closed (Bad file "
             "descriptor)";
    default:
      return "gpio: waiting for a line event failed";
  }
}

const char* read_error(int err) {
  switch (err) {
    case ENODEV:
      return "gpio: reading line events failed: the GPIO chip is gone (No such device)";
    case EIO:
      return "gpio: reading line events failed: Input/output error";
    default:
      return "gpio: reading line events failed";
  }
}

util::Nanos to_ns(const timespec& ts) {
  return static_cast<util::Nanos>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

SyncEvent EdgeBurstDetector::classify(const util::Nanos* t_ns, std::size_t count) {
  SyncEvent event{SyncStatus::ok, t_ns[count - 1], 1, ""};
  for (std::size_t i = 0; i < count; ++i) {
    const bool too_close = have_last_ && t_ns[i] - last_edge_ns_ < min_interval_ns_;
    if (too_close) {
      ++event.events;
    } else if (i > 0) {
      ++missed_edges_;
    }
    have_last_ = true;
    last_edge_ns_ = t_ns[i];
  }
  return event;
}

util::Nanos sync_min_edge_interval_ns(double min_interval_s, double period_s) {
  return util::seconds_to_ns(min_interval_s > 0.0 ? min_interval_s : period_s / 2.0);
}

util::Result<std::unique_ptr<GpiodSync>> GpiodSync::open(const GpioSyncOptions& config,
                                                         double period_s) {
  if (config.line > max_gpio_line) {
    return util::fail("sync.gpio.line: " + std::to_string(config.line) + "; allowed: 0 .. " +
                      std::to_string(max_gpio_line));
  }
  const std::string chip_text = "GPIO chip '" + config.chip + "'";
  gpiod_chip* chip = gpiod_chip_open_lookup(config.chip.c_str());
  if (chip == nullptr) {
    return util::fail("sync.gpio.chip: cannot open " + chip_text + ": " + errno_text(errno) +
                      " (expected a chip name like gpiochip0, a path like /dev/gpiochip0, a "
                      "label or a number)");
  }
  gpiod_line* line = gpiod_chip_get_line(chip, config.line);
  if (line == nullptr) {
    const int err = errno;
    const unsigned lines = gpiod_chip_num_lines(chip);
    gpiod_chip_close(chip);
    if (config.line >= lines) {
      return util::fail("sync.gpio.line: " + chip_text + " has no line " +
                        std::to_string(config.line) + " (it has " + std::to_string(lines) +
                        " lines, 0.." + std::to_string(lines - 1) + ")");
    }
    return util::fail("sync.gpio.line: " + chip_text + " line " + std::to_string(config.line) +
                      ": " + errno_text(err));
  }
  if (gpiod_line_request_rising_edge_events(line, consumer) != 0) {
    const int err = errno;
    gpiod_chip_close(chip);
    return util::fail("sync.gpio: cannot request rising-edge events on " + chip_text + " line " +
                      std::to_string(config.line) + " as \"" + consumer + "\": " + errno_text(err));
  }
  return std::unique_ptr<GpiodSync>(
      new GpiodSync(chip, line, sync_min_edge_interval_ns(config.min_interval_s, period_s)));
}

GpiodSync::GpiodSync(gpiod_chip* chip, gpiod_line* line, util::Nanos min_interval_ns)
    : chip_(chip), line_(line), detector_(min_interval_ns) {}

GpiodSync::~GpiodSync() {
  gpiod_line_release(line_);
  gpiod_chip_close(chip_);
}

SyncEvent GpiodSync::wait(util::Nanos deadline_ns) {
  int ready = 0;
  for (;;) {
    const util::Nanos left = deadline_ns - util::monotonic_now_ns();
    const timespec timeout = util::to_timespec(left > 0 ? left : 0);
    ready = gpiod_line_event_wait(line_, &timeout);
    // A signal cuts the wait short: wait again for what is left of the same deadline.
    if (!(ready < 0 && errno == EINTR)) break;
  }
  if (ready == 0) return SyncEvent{SyncStatus::timeout, 0, 0, ""};
  if (ready < 0) return SyncEvent{SyncStatus::error, 0, 0, wait_error(errno)};

  // The wait said at least one event is queued, so this read returns at once with all of them.
  gpiod_line_event events[max_events];
  const int count = gpiod_line_event_read_multiple(line_, events, max_events);
  if (count < 0) return SyncEvent{SyncStatus::error, 0, 0, read_error(errno)};
  if (count == 0) {
    return SyncEvent{SyncStatus::error, 0, 0, "gpio: the line said an event was ready, none was"};
  }
  util::Nanos t_ns[max_events];
  for (int i = 0; i < count; ++i) t_ns[i] = to_ns(events[i].ts);
  return detector_.classify(t_ns, static_cast<std::size_t>(count));
}

}  // namespace contourd::io
