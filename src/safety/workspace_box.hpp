#pragma once
// The workspace box (safety.workspace_*_mm): the commanded motion is accumulated from the pose
// where the robot stood when the connection started (RelTool semantics: translate in the tool
// frame, then rotate about the new TCP), and a step whose translation would take the TCP out of
// the box is shortened to end on the box's face (its rotation still goes through whole); from
// outside, a step that would take it further out is held. Steps that stay inside, or bring the
// TCP back towards the box, pass. The TCP redefinition (L_mid + dz) is not
// accumulated: it moves the reference point by at most the stroke.
#include <Eigen/Geometry>

#include "contourd/protocol/frames.hpp"
#include "contourd/safety/command_limits.hpp"

namespace contourd::safety {

class WorkspaceBox {
 public:
  explicit WorkspaceBox(const CommandLimits& limits);

  /// Accumulate `frame` if admitted; otherwise shorten its translation to the box's face (to
  /// zero at the face or outside), accumulate what is left with the whole rotation, and return
  /// false.
  bool admit(protocol::CommandFrame& frame);
  void reset() { pose_.setIdentity(); }
  const Eigen::Isometry3d& pose() const { return pose_; }
  /// Distance of `p` from the box, mm (0 inside).
  double outside_by(const Eigen::Vector3d& p) const;

 private:
  Eigen::Vector3d min_mm_, max_mm_;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
};

}  // namespace contourd::safety
