#pragma once
// The robot's commanded path as the daemon knows it: the chain of targets the RAPID
// module builds from our commands, anchored to the targets its status frames report, with the
// time each command was sent. The module (rapid/ContourServer.mod, HandleCommand) applies a MOTION
// step to its last commanded target with the TCP redefined at L_mid + dz:
//
//   TCP  = mid + R (0, 0, dz)                      (the last target, re-expressed for the new TCP)
//   TCP' = TCP + R (ddx, ddy, ddz),  R' = R Rx(dtheta_x) Ry(dtheta_y)      (RelTool, x then y)
//   mid' = TCP' - R' (0, 0, dz)
//
// where `mid` is the tool's mid-stroke point (the TCP with dz = 0): poses are kept as mid points,
// which do not depend on the extension each command carried. A step without MOTION moves nothing.
// The commanded path between two sends is taken as the straight line (and slerp) between the two
// targets; the robot executes it some lag later (what `at` is asked for). Pure computation, fixed
// size, no allocation.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "contourd/prediction/geometry.hpp"

namespace contourd::prediction {

/// A commanded target: the tool's mid-stroke point and orientation (columns: the tool's axes),
/// both in the robot base frame.
struct ChainPose {
  Vec3 mid_mm = Vec3::Zero();
  Mat3 rot = Mat3::Identity();
};

/// One command as the robot applies it (the values of the frame that was sent).
struct ChainStep {
  double ddx_mm = 0.0, ddy_mm = 0.0, ddz_mm = 0.0;
  double dz_mm = 0.0;  ///< the extension the TCP is redefined with
  double dtheta_x_deg = 0.0, dtheta_y_deg = 0.0;
  bool motion = false;  ///< MOTION flag: without it nothing moves
};

/// The module's rule above: the target after `step`, from the target `from`.
ChainPose apply_step(const ChainPose& from, const ChainStep& step);

/// A status frame's target (the TCP of the tool in force, orientation) as a mid-stroke pose.
ChainPose pose_from_tcp(const Vec3& tcp_mm, const Mat3& rot, double tool_dz_mm);

/// How far apart two poses are, for locating one on the path: the mid points' distance plus the
/// turn between the orientations counted as the move of a point `turn_radius_mm` from its axis
/// (a tool turning about its TCP at mid stroke moves its mid point hardly at all).
inline constexpr double turn_radius_mm = 100.0;
/// The pose `b` relative to `a` as one 6-vector: (mid_b - mid_a, turn_radius_mm x rotation
/// vector of a^T b), in mm.
Eigen::Matrix<double, 6, 1> pose_offset_mm(const ChainPose& a, const ChainPose& b);

/// Where a pose of the robot's path planner lies on the commanded path (CommandChain::locate).
struct PathFix {
  bool found = false;
  double t_s = 0.0;      ///< the commanded path's time of the nearest point
  double miss_mm = 0.0;  ///< how far the pose is from it
};

class CommandChain {
 public:
  static constexpr std::size_t capacity = 128;

  /// Start over from the target the robot reports when a connection starts (status seq 0, the
  /// TCP at mid stroke), at time `t_s`.
  void start(const ChainPose& pose, double t_s);
  /// Forget everything (a stop, a fault, a lost connection): start() is needed again.
  void clear() {
    count_ = 0;
    started_ = false;
  }
  bool started() const { return started_; }

  /// A command sent at `t_s` with sequence number `seq`. Ignored before start(); the oldest
  /// entry goes once `capacity` are kept.
  void sent(std::uint32_t seq, const ChainStep& step, double t_s);
  /// The robot's own target after command `seq` (a status frame: TCP position and rotation in the
  /// base frame, the TCP of that command's tool), accepted at `t_s`: the chain from `seq` on is
  /// re-anchored to it, and the command's time becomes `t_s` (the robot takes a command when its
  /// path has room, which may be a cycle after it was sent; its lag counts from then). False
  /// (nothing changed) if `seq` is not among the commands kept.
  bool anchor(std::uint32_t seq, const Vec3& tcp_mm, const Mat3& rot, double t_s);

  /// The target after every command sent.
  const ChainPose& end() const { return count_ > 0 ? entry(count_ - 1).pose : start_pose_; }
  /// The commanded path at time `t_s` (between two commands: interpolated; before the start, the
  /// start pose: the robot stood there, at rest, when the connection or a stop started it). False
  /// before start().
  bool at(double t_s, ChainPose& out) const;
  std::size_t size() const { return count_; }

  /// The extension of the tool in force after command `seq` (seq 0 or none kept: the start's):
  /// what a status frame's TCP of that seq is measured with.
  double tool_dz_after(std::uint32_t seq) const;
  /// The time at which the commanded path passes nearest to `pose` (a pose the robot's path
  /// planner reports; distances as pose_offset_mm): the nearest point on the straight
  /// pieces between consecutive targets at least `min_step_mm` apart, up to time `t_max_s`, if it
  /// lies within `max_miss_mm`. Not found where it would be ambiguous: at the end of a piece after
  /// which the path stands still (the robot may be waiting there), or at the start of one before
  /// which it did (it may not have left yet). Only times from `t_from_s` on count (the planner only
  /// moves forward along the path: the time it was found at last), and of the pieces that pass
  /// within `slack_mm` of the nearest, the earliest: a path that passes the same place twice (an
  /// operator going back over it) is read at the pass the planner reaches first.
  PathFix locate(const ChainPose& pose, double t_max_s, double min_step_mm, double max_miss_mm,
                 double t_from_s = -std::numeric_limits<double>::infinity(),
                 double slack_mm = 0.1) const;
  /// Whether `pose` is within `near_mm` of the start pose (pose_offset_mm), and the time the
  /// commanded path leaves the start (the start of its first piece at least `min_step_mm` long) in
  /// `leaves_t_s`; false if it has no such piece (nothing to leave for yet) or the pose is
  /// elsewhere.
  bool at_start(const ChainPose& pose, double min_step_mm, double near_mm,
                double& leaves_t_s) const;

 private:
  struct Entry {
    std::uint32_t seq = 0;
    double t_s = 0.0;
    ChainStep step;
    double tool_dz_mm = 0.0;  ///< the extension of the tool in force after this command
    ChainPose pose;           ///< the target after this command
  };
  const Entry& entry(std::size_t i) const {  // 0: oldest
    return entries_[(head_ + capacity - count_ + i) % capacity];
  }
  Entry& entry(std::size_t i) { return entries_[(head_ + capacity - count_ + i) % capacity]; }

  std::array<Entry, capacity> entries_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  bool started_ = false;
  ChainPose start_pose_;
  double start_t_s_ = 0.0;
  double start_tool_dz_mm_ = 0.0;
};

}  // namespace contourd::prediction
