#include "contourd/prediction/turn_memory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace contourd::prediction {

void TurnMemory::clear() {
  count_ = 0;
  sharpest_per_mm_ = 0.0;
  fastest_change_per_mm2_ = 0.0;
}

void TurnMemory::add(double path_mm, const Vec3& normal, const Vec3& travel) {
  Mark m{path_mm, normal, 0.0, false};
  const Vec3 axis = normal.cross(travel);  // a turn about it towards +travel is positive
  for (std::size_t back = 0; back < count_; ++back) {
    const Mark& old = mark(back);
    const double ds = path_mm - old.path_mm;
    if (ds < turn_span_mm && back + 1 < count_) continue;  // the newest one far enough back
    if (ds >= min_span_mm) {
      const Vec3 turn = old.normal.cross(normal);
      m.rate_per_mm = std::atan2(turn.dot(axis), old.normal.dot(normal)) / ds;
      m.full_span = ds >= turn_span_mm;
    }
    break;
  }
  if (count_ > 0) {
    const double fade = std::exp(-(path_mm - mark(0).path_mm) / memory_mm);
    sharpest_per_mm_ *= fade;
    fastest_change_per_mm2_ *= fade;
  }
  if (m.full_span) {
    sharpest_per_mm_ = std::max(sharpest_per_mm_, std::abs(m.rate_per_mm));
    for (std::size_t back = 0; back < count_; ++back) {
      const Mark& old = mark(back);
      const double ds = path_mm - old.path_mm;
      if (ds < turn_span_mm) continue;
      if (old.full_span) {
        fastest_change_per_mm2_ =
            std::max(fastest_change_per_mm2_, std::abs(m.rate_per_mm - old.rate_per_mm) / ds);
      }
      break;
    }
  }
  marks_[head_] = m;
  head_ = (head_ + 1) % capacity;
  count_ = std::min(count_ + 1, capacity);
}

double TurnMemory::held_mm() const {
  if (count_ == 0) return 0.0;
  const Mark& now = mark(0);
  if (std::abs(now.rate_per_mm) < flat_per_mm) return std::numeric_limits<double>::infinity();
  double held = 0.0;
  for (std::size_t back = 1; back < count_; ++back) {
    const Mark& m = mark(back);
    if (m.rate_per_mm * now.rate_per_mm <= 0.0 ||
        std::abs(m.rate_per_mm) < 0.5 * std::abs(now.rate_per_mm)) {
      break;
    }
    held = now.path_mm - m.path_mm;
  }
  return held;
}

}  // namespace contourd::prediction
