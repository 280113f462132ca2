#pragma once
// The robot's lag measured from its own reports (protocol v1.1): each path frame says
// where the robot's path planner is; CommandChain::locate finds when the commanded path was there;
// the difference is one measurement of how far the planner runs behind the commands it took. The
// estimate is the median of the newest five, so that a stray one (a corner cut by the fly-by zone,
// a stop) does not move it, while it still follows the lag as the robot's look-ahead fills after
// a start (from about a quarter of a second to the whole lag within a second, on the paper's
// timing). Pure computation, fixed size, no allocation.
#include <array>
#include <cstddef>

namespace contourd::prediction {

class LagEstimate {
 public:
  static constexpr std::size_t window = 5;  ///< measurements the median is taken over
  static constexpr std::size_t needed = 1;  ///< before the estimate counts as known
  static constexpr double max_lag_s = 5.0;  ///< a measurement beyond this (or below 0) is refused

  /// One measurement; false (and ignored) outside [0, max_lag_s] or not finite.
  bool add(double lag_s);
  bool known() const { return count_ >= needed; }
  /// The median of the newest `window` measurements (0 while none).
  double lag_s() const;
  std::size_t count() const { return count_; }
  void clear() { count_ = 0; }

 private:
  std::array<double, window> samples_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;  ///< up to `window`
};

}  // namespace contourd::prediction
