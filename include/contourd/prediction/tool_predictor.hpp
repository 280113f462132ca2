#pragma once
// The predictive mode's model: what the tool will read once the command computed now
// has been executed, some lag from now.
//
//   1. The commanded path (CommandChain): every command sent, anchored to the targets the robot's
//      status frames report. Its end is where this cycle's command starts from: the corrections
//      still in flight are in it (Smith-predictor style), so the same error is not corrected
//      again while the first correction is still queued.
//   2. Contact samples: a reading taken at t was made with the tool where the robot's path
//      planner stood at t - servo_lag_s (the servos lag behind it; no robot reports by how much),
//      interpolated between the newest path frames (protocol v1.1; PlannerTrack). There the plate
//      pivot is at mid + R (0, 0, dz) and the surface normal (towards the tool)
//      R Rx(theta_x) Ry(theta_y) (0, 0, -1), in the base frame. A sample counts in the fit by how
//      well its pose is known: the planner turning fast, its time's uncertainty matters. Without
//      path frames around that time (lag_source configured, or right after a start): the
//      commanded path's pose of t - L.
//      The lag L is measured (lag_source robot): each path frame says where the planner is; the
//      commanded path was there L_path earlier (CommandChain::locate, LagEstimate's median);
//      L = L_path + servo_lag_s. Or L = lag_s as configured (lag_source configured). It sets the
//      blind horizon's distance (speed x (L + cycle)).
//      A reading at or near an end stop of the tool (end_stop_margin of tool_stroke_mm or
//      tool_joint_range_deg) is no sample: the fit starts over and, for one lag after it, the
//      status is end_stop. A height change two contacts' slopes do not explain (1 mm) is a step:
//      the fit and the turn memory start over.
//   3. The surface ahead (SurfaceFit, anchored on the newest contact; TurnMemory, the turn rate
//      of the normals and what is remembered of it): a quadratic (or cubic) height profile along
//      the travel, over the newest window_mm of the path, predicts the surface point P* and
//      normal n* under the end of the commanded path plus this cycle's tangential step. Its
//      curvature is extrapolated only as far as it has held behind, and the normal turns at most
//      at the rate measured at the newest contact.
//   4. The predicted readings there, with the tool as commanded (mid point M, axes R), and the
//      same at the end of the path before this cycle's step (one fit, two points):
//        dz      = (M - P*) . n* / (-z . n*)          (the shaft reaches out to the surface)
//        theta   = the plate angles that make R^T n* the plate normal (conventions.hpp):
//                  n_tool = R^T n*,  theta_y = asin(-n_tool.x),  theta_x = atan2(n_tool.y,
//                  -n_tool.z)
//
// What it assumes: the servos follow the planner a constant time behind (servo_lag_s); the
// surface is smooth over the window and the distance ahead (lag x speed); the robot executes the
// commanded path (its planner follows it closely). It cannot see an edge or a step before the
// tool has touched it, nor a curvature that changes within the distance ahead. When it cannot
// predict it says why (status) and the law falls back to the paper's. Pure computation, fixed size,
// no allocation.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "contourd/control/params.hpp"
#include "contourd/prediction/command_chain.hpp"
#include "contourd/prediction/lag_estimate.hpp"
#include "contourd/prediction/planner_track.hpp"
#include "contourd/prediction/surface_fit.hpp"
#include "contourd/prediction/tool_prediction.hpp"
#include "contourd/prediction/turn_memory.hpp"

namespace contourd::prediction {

using control::LagSource;
using control::PredictionParams;

/// What the robot's status frames report.
enum class StatusPoses : std::uint8_t {
  /// The RAPID socket module: each status the target after command seq (the TCP of that
  /// command's extension), path frames the planner's pose (protocol v1.1).
  socket_targets,
  /// EGM: each EgmRobot the robot's measured pose (feedBack, the fixed tool's TCP at mid stroke),
  /// taken as the path frame; the commanded path is the references sent, which EGM takes at once
  /// (the PC's planned pose is the chain's end, no target to anchor to).
  egm_feedback,
};

class ToolPredictor {
 public:
  explicit ToolPredictor(const PredictionParams& params,
                         StatusPoses poses = StatusPoses::socket_targets);

  /// Forget the path and the surface (a reconnect, a stop, a fault reset).
  void reset();
  /// A status frame: the robot's target after command `seq` (seq 0: a connection's first
  /// frame), TCP position and orientation in the base frame, at time `t_s`.
  void robot_target(std::uint32_t seq, const Vec3& tcp_mm, const Mat3& rot, double t_s);
  /// A path frame (protocol v1.1) with status seq `seq`: the path planner's TCP (the tool of
  /// command `seq`) and orientation at `t_s`. Located on the commanded path, it measures the lag.
  void robot_path(std::uint32_t seq, const Vec3& tcp_mm, const Mat3& rot, double t_s);
  /// The lag in use: measured (plus servo_lag_s) or configured; negative while unmeasured. While
  /// the planner has not yet left the start, at least the time since the path left it.
  double lag_s() const;
  const LagEstimate& lag_estimate() const { return lag_; }
  /// A command sent at `t_s`.
  void command_sent(std::uint32_t seq, const ChainStep& step, double t_s);
  /// A reading taken at `t_s`: one contact sample.
  void observe(double dz_mm, double theta_x_deg, double theta_y_deg, double t_s);
  /// The readings once a command from the end of the path, moving the tool by `step_tool_mm`
  /// (tool frame) and correcting nothing, has executed.
  ToolPrediction predict(const Vec3& step_tool_mm) const;

  const CommandChain& chain() const { return chain_; }
  const PredictionParams& params() const { return params_; }

 private:
  /// A step or an edge between the newest contact and `s`: the height changed by more than the
  /// two contacts' slopes explain.
  bool is_step(const SurfaceSample& s) const;
  /// Beyond the newest contact the normal turns at most at the rate there (plus turn_noise_deg),
  /// the height at most by half that curvature: a curvature that grows is not extrapolated.
  void cap_turn(SurfacePrediction& sp, double ahead_mm) const;

  PredictionParams params_;
  StatusPoses poses_;
  CommandChain chain_;
  SurfaceFit fit_;
  LagEstimate lag_;
  PlannerTrack track_;  ///< the newest path frames: where the robot stood at a reading
  double planner_t_s_ = -std::numeric_limits<double>::infinity();  ///< where it was found last
  bool have_planned_ = false;
  ChainPose planned_;  ///< the previous path frame's
  /// While the newest path frame has the planner still at the start of a path that has moved
  /// on: the lag is at least the time since the path left the start (a bound, not a measurement:
  /// it covers the first cycles after a start, before the first move has reached the robot).
  bool planner_at_start_ = false;
  double lag_floor_s_ = 0.0;
  std::uint32_t newest_seq_ = 0;  ///< of the newest command sent: a restart waits for its status
  bool any_sent_ = false;
  double tool_dz_mm_ = 0.0;  ///< the extension in force after the newest command
  bool have_sample_ = false;
  SurfaceSample newest_;
  TurnMemory turns_;              ///< of the contacts since the reset (or the last step)
  double contact_path_mm_ = 0.0;  ///< the newest contact's distance along the path, mm
  double end_stop_t_s_ = -std::numeric_limits<double>::infinity();  ///< the newest such reading
  double newest_read_t_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace contourd::prediction
