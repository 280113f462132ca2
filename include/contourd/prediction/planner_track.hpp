#pragma once
// Where the robot really was when a reading was taken (protocol v1.1): the path frames
// say where its path planner stood at each status; the servos follow the planner a time constant
// behind (servo_lag_s), so the tool stood at the planner's pose of servo_lag_s before the reading.
// That pose is interpolated between the newest path frames (position linearly, orientation by
// slerp), directly from the robot's reports: no lag estimate and no replay of the commanded path,
// so it stays right while the robot's look-ahead fills after a start, when the lag grows from a
// fraction of a second to its whole within a second. Pure computation, fixed size, no allocation.
#include <array>
#include <cstddef>

#include "contourd/prediction/command_chain.hpp"

namespace contourd::prediction {

class PlannerTrack {
 public:
  static constexpr std::size_t capacity = 4;  ///< path frames kept (servo lags up to 3 cycles)

  void clear() { count_ = 0; }
  /// A path frame's pose at `t_s`; one not later than the newest is ignored.
  void add(const ChainPose& pose, double t_s);
  /// The planner's pose at `t_s`, between the oldest and the newest frame kept, or up to `ahead_s`
  /// beyond the newest (the newest two carried on: a reading taken just after its status). False
  /// outside.
  bool at(double t_s, double ahead_s, ChainPose& out) const;
  /// ... and how fast the orientation turned there (deg/s; between the frames around it, or the
  /// newest two beyond them; 0 with one frame).
  bool at(double t_s, double ahead_s, ChainPose& out, double& turn_deg_s) const;
  std::size_t count() const { return count_; }

 private:
  struct Entry {
    ChainPose pose;
    double t_s = 0.0;
  };
  const Entry& from_newest(std::size_t k) const {
    return entries_[(head_ + capacity - 1 - k) % capacity];
  }
  std::array<Entry, capacity> entries_{};
  std::size_t head_ = 0;   ///< where the next one goes
  std::size_t count_ = 0;  ///< up to capacity
};

}  // namespace contourd::prediction
