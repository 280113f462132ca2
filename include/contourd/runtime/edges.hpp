#pragma once
// What the cycle acts on or logs once per occurrence rather than once per cycle: a button going
// down, a limit being reached, a counter moving. Each remembers only what it saw last.
namespace contourd::runtime {

/// True once each time the condition becomes true (false before the first look).
class RisingEdge {
 public:
  bool rose(bool now) {
    const bool rose = now && !was_;
    was_ = now;
    return rose;
  }

 private:
  bool was_ = false;
};

/// True each time a value (a counter, a generation) differs from the last look's.
template <typename T>
class Changed {
 public:
  explicit Changed(T initial) : last_(initial) {}
  bool changed(T now) {
    const bool changed = now != last_;
    last_ = now;
    return changed;
  }

 private:
  T last_;
};

}  // namespace contourd::runtime
