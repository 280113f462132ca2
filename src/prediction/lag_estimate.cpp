#include "contourd/prediction/lag_estimate.hpp"

#include <algorithm>
#include <cmath>

namespace contourd::prediction {

bool LagEstimate::add(double lag_s) {
  if (!std::isfinite(lag_s) || lag_s < 0.0 || lag_s > max_lag_s) return false;
  samples_[head_] = lag_s;
  head_ = (head_ + 1) % window;
  count_ = std::min(count_ + 1, window);
  return true;
}

double LagEstimate::lag_s() const {
  if (count_ == 0) return 0.0;
  std::array<double, window> sorted{};
  std::copy_n(samples_.begin(), count_, sorted.begin());  // the newest `count_` are the first ones
  // until the ring has wrapped; after that every slot is one of the newest `window`.
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(count_ / 2);
  std::nth_element(sorted.begin(), mid, sorted.begin() + static_cast<std::ptrdiff_t>(count_));
  if (count_ % 2 == 1) return *mid;
  const double upper = *mid;
  const double lower = *std::max_element(sorted.begin(), mid);
  return 0.5 * (lower + upper);
}

}  // namespace contourd::prediction
