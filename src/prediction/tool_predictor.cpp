#include "contourd/prediction/tool_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace contourd::prediction {
namespace {

static_assert(SurfaceFit::capacity == PredictionParams::max_samples_limit,
              "control.prediction.max_samples is validated against the fit's ring");

/// A height change between two contacts beyond what their slopes explain by more than this is a
/// step or an edge: the surface before it says nothing about the surface after.
constexpr double step_mm = 1.0;
/// Beyond the newest contact the predicted normal turns at most as the turn rate there says, and
/// this much more ...
constexpr double turn_noise_deg = 0.5;
/// ... and its height departs from the newest tangent plane at most as much, and this much more.
constexpr double height_noise_mm = 0.3;
/// In the fit a slope error of 1 weighs as a height error of this: the normals (0.2 deg) are the
/// tool's precise measurement, the heights carry the shaft's and the robot's errors.
constexpr double slope_weight_mm = 200.0;

/// The tool axis this far from the predicted normal (cos 60 deg) makes the predicted extension
/// meaningless: the tool is not standing on the surface.
constexpr double min_axis_cos = 0.5;

/// Locating a path frame on the commanded path (CommandChain::locate): only on pieces that move at
/// least this much (pose_offset_mm: 0.5 mm or 0.29 deg; slower, the time along them is too
/// uncertain) ...
constexpr double lag_min_step_mm = 0.5;
/// ... or, with EGM, this much: a piece is one 4 ms reference, so its time is known to 4 ms
/// however little it moves (at 100 mm/s a reference moves 0.4 mm).
constexpr double egm_lag_min_step_mm = 0.02;
/// ... and within this of them (the fly-by zone cuts corners by less; more is not our path).
constexpr double lag_max_miss_mm = 5.0;
/// A reading up to this long after the newest path frame's time less servo_lag_s still takes its
/// pose from the newest path frames, carried on (a reading follows its status by the sync delay).
constexpr double track_ahead_s = 0.05;
/// The time of the pose a reading was taken at is known to within about this (the servo is not a
/// pure delay, the planner not uniform between path frames: turns at 19 deg/s left normals 0.3 deg
/// off in the static steps) ...
constexpr double pose_time_uncertainty_s = 0.02;
/// ... against the plate's own scatter at rest (it rocks on the surface by about this): a sample
/// taken while turning that fast counts 1 / (1 + (turn rate x uncertainty / scatter)^2).
constexpr double reading_noise_deg = 0.2;

SurfaceFitLimits fit_limits(const PredictionParams& p) {
  SurfaceFitLimits l;
  l.window_mm = p.window_mm;
  l.cubic_span_mm = p.cubic_span_mm;
  l.max_samples = p.max_samples;
  // One contact with its normal is already a tangent plane; how far ahead it may be trusted is
  // the motion priority's business (the blind horizon), not a refusal.
  l.min_samples = 1;
  l.min_span_mm = 0.0;
  l.quadratic_span_mm = 5.0;  // the normals give the slope: a curvature over a short span already
  l.max_extrapolation = std::numeric_limits<double>::infinity();
  l.anchor_newest = true;
  l.slope_weight_mm = slope_weight_mm;
  return l;
}

}  // namespace

const char* to_string(const ToolPrediction& p) {
  switch (p.status) {
    case PredictionStatus::off:
      return "off";
    case PredictionStatus::no_robot_target:
      return "no_robot_target";
    case PredictionStatus::lag_unmeasured:
      return "lag_unmeasured";
    case PredictionStatus::history_short:
      return "history_short";
    case PredictionStatus::fit_refused:
      return to_string(p.fit);
    case PredictionStatus::tool_off_normal:
      return "tool_off_normal";
    case PredictionStatus::end_stop:
      return "end_stop";
    case PredictionStatus::ok:
      return "ok";
  }
  return "unknown";
}

ToolPredictor::ToolPredictor(const PredictionParams& params, StatusPoses poses)
    : params_(params), poses_(poses), fit_(fit_limits(params)) {}

void ToolPredictor::reset() {
  // The robot's look-ahead empties with its path (a stop, a new connection): its lag starts short
  // and is measured again.
  lag_.clear();
  track_.clear();
  planner_t_s_ = -std::numeric_limits<double>::infinity();
  have_planned_ = false;
  planner_at_start_ = false;
  chain_.clear();
  fit_.clear();
  have_sample_ = false;
  end_stop_t_s_ = -std::numeric_limits<double>::infinity();
  turns_.clear();
  contact_path_mm_ = 0.0;
}

void ToolPredictor::robot_target(std::uint32_t seq, const Vec3& tcp_mm, const Mat3& rot,
                                 double t_s) {
  if (chain_.started()) {
    // EGM reports where the robot is, not a target: the references sent are the path.
    if (poses_ == StatusPoses::socket_targets) chain_.anchor(seq, tcp_mm, rot, t_s);
    return;
  }
  // Start only from the target after the newest command sent (none in flight that the chain would
  // miss): a connection's first frame, or a status answering the newest command.
  if (seq == 0) {
    chain_.start(pose_from_tcp(tcp_mm, rot, 0.0), t_s);
    return;
  }
  if (any_sent_ && seq == newest_seq_) chain_.start(pose_from_tcp(tcp_mm, rot, tool_dz_mm_), t_s);
}

void ToolPredictor::robot_path(std::uint32_t seq, const Vec3& tcp_mm, const Mat3& rot, double t_s) {
  if (!chain_.started()) return;
  // EGM's poses are the fixed tool's, its TCP at mid stroke whatever the extension commanded.
  const double tool_dz = poses_ == StatusPoses::egm_feedback ? 0.0 : chain_.tool_dz_after(seq);
  const ChainPose planned = pose_from_tcp(tcp_mm, rot, tool_dz);
  track_.add(planned, t_s);
  const double min_step_mm =
      poses_ == StatusPoses::egm_feedback ? egm_lag_min_step_mm : lag_min_step_mm;
  const bool moved = have_planned_ && pose_offset_mm(planned_, planned).norm() >= min_step_mm;
  planned_ = planned;
  have_planned_ = true;
  // Not yet found on the path since it started, and still at its start: the first move has not
  // reached the planner, so the lag is at least the time since the path left the start. (Once
  // found, a pose at the start is the path coming back there.)
  double leaves_t_s = 0.0;
  planner_at_start_ = !std::isfinite(planner_t_s_) &&
                      chain_.at_start(planned, min_step_mm, 0.1 * min_step_mm, leaves_t_s);
  if (planner_at_start_) {
    lag_floor_s_ = std::max(0.0, t_s - leaves_t_s);
    return;
  }
  // Only a moving planner says when it is where it is: standing (done, or waiting for a
  // command), it could have arrived at any time.
  if (!moved) return;
  // It moves forward along the path: from where it was found last on.
  const PathFix fix = chain_.locate(planned, t_s, min_step_mm, lag_max_miss_mm, planner_t_s_);
  if (!fix.found) return;
  lag_.add(t_s - fix.t_s);
  planner_t_s_ = fix.t_s;
}

double ToolPredictor::lag_s() const {
  if (params_.lag_source == LagSource::configured) return params_.lag_s;
  if (planner_at_start_) {
    return std::max(lag_floor_s_, lag_.known() ? lag_.lag_s() : 0.0) + params_.servo_lag_s;
  }
  return lag_.known() ? lag_.lag_s() + params_.servo_lag_s : -1.0;
}

void ToolPredictor::command_sent(std::uint32_t seq, const ChainStep& step, double t_s) {
  if (step.motion) tool_dz_mm_ = step.dz_mm;
  newest_seq_ = seq;
  any_sent_ = true;
  chain_.sent(seq, step, t_s);
}

bool ToolPredictor::is_step(const SurfaceSample& s) const {
  // A step or an edge: the height changed by more than the slopes of the two contacts explain.
  const Vec3& up = newest_.normal;
  const Vec3 rel = s.point_mm - newest_.point_mm;
  const Vec3 along = rel - rel.dot(up) * up;
  const double ds = along.norm();
  if (ds < 1e-6) return false;
  const Vec3 travel = along / ds;
  const auto slope = [&](const Vec3& n) {
    return n.dot(up) > 0.1 ? -n.dot(travel) / n.dot(up) : 0.0;
  };
  const double explained = 0.5 * (slope(newest_.normal) + slope(s.normal)) * ds;
  return std::abs(rel.dot(up) - explained) > step_mm;
}

void ToolPredictor::observe(double dz_mm, double theta_x_deg, double theta_y_deg, double t_s) {
  if (!std::isfinite(dz_mm) || !std::isfinite(theta_x_deg) || !std::isfinite(theta_y_deg)) return;
  const double lag = lag_s();
  if (!chain_.started() || lag < 0.0) return;
  newest_read_t_s_ = t_s;
  const double near = 1.0 - params_.end_stop_margin;
  if (std::abs(dz_mm) >= near * params_.tool_stroke_mm ||
      std::abs(theta_x_deg) >= near * params_.tool_joint_range_deg ||
      std::abs(theta_y_deg) >= near * params_.tool_joint_range_deg) {
    end_stop_t_s_ = t_s;
    fit_.clear();
    have_sample_ = false;
    turns_.restart();
    return;
  }
  // Where the tool stood: from the path frames when the lag is the robot's (the planner's pose
  // servo_lag_s ago, a cycle's extrapolation at most), else the commanded path one lag ago.
  ChainPose executed;
  double turn_deg_s = 0.0;
  const bool tracked = params_.lag_source == LagSource::robot &&
                       track_.at(t_s - params_.servo_lag_s, track_ahead_s, executed, turn_deg_s);
  if (!tracked) chain_.at(t_s - lag, executed);
  SurfaceSample s;
  s.point_mm = executed.mid_mm + executed.rot * Vec3(0.0, 0.0, dz_mm);
  s.normal = executed.rot * plate_orientation(theta_x_deg, theta_y_deg) * Vec3(0.0, 0.0, -1.0);
  // The pose is known to within pose_time_uncertainty_s: turning fast, the normal less so.
  const double pose_error_deg = turn_deg_s * pose_time_uncertainty_s;
  s.weight =
      1.0 / (1.0 + (pose_error_deg / reading_noise_deg) * (pose_error_deg / reading_noise_deg));
  const Vec3 step = have_sample_ ? Vec3(s.point_mm - newest_.point_mm) : Vec3::Zero();
  if (have_sample_ && is_step(s)) {
    // An edge or a step: the surface before it says nothing about the surface after.
    fit_.clear();
    turns_.clear();
  }
  fit_.add(s);
  if (have_sample_) {
    const Vec3 along = step - step.dot(s.normal) * s.normal;
    contact_path_mm_ += along.norm();
    if (along.norm() > 1e-6) turns_.add(contact_path_mm_, s.normal, along.normalized());
  }
  newest_ = s;
  have_sample_ = true;
}

void ToolPredictor::cap_turn(SurfacePrediction& sp, double ahead_mm) const {
  // Beyond the newest contact the normal turns at most at the rate measured there: a curvature
  // that grows is not extrapolated (it may as well stop growing), so the prediction is never
  // further off than the turn it predicts.
  const double a = std::max(0.0, ahead_mm);
  const double allowed = turns_.rate_per_mm() * a + deg_to_rad(turn_noise_deg);
  const double turned = std::acos(std::clamp(sp.normal.dot(newest_.normal), -1.0, 1.0));
  if (turned > allowed && turned > 1e-9) {
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(newest_.normal, sp.normal);
    const Eigen::Quaterniond part = Eigen::Quaterniond::Identity().slerp(allowed / turned, q);
    sp.normal = (part * newest_.normal).normalized();
  }
  const double h = (sp.point_mm - newest_.point_mm).dot(newest_.normal);
  const double h_allowed = 0.5 * turns_.rate_per_mm() * a * a + height_noise_mm;
  if (std::abs(h) > h_allowed) sp.point_mm -= (h - std::copysign(h_allowed, h)) * newest_.normal;
}

ToolPrediction ToolPredictor::predict(const Vec3& step_tool_mm) const {
  ToolPrediction out;
  if (!params_.enabled) return out;
  if (!chain_.started()) {
    out.status = PredictionStatus::no_robot_target;
    return out;
  }
  out.lag_s = lag_s();
  if (out.lag_s < 0.0) {
    out.status = PredictionStatus::lag_unmeasured;
    return out;
  }
  if (newest_read_t_s_ - end_stop_t_s_ <= out.lag_s) {
    out.status = PredictionStatus::end_stop;
    return out;
  }
  if (!have_sample_) {
    out.status = PredictionStatus::history_short;
    return out;
  }
  const ChainPose& end = chain_.end();
  const Vec3 mid = end.mid_mm + end.rot * step_tool_mm;
  const Vec3& up = newest_.normal;
  const Vec3 rel = mid - newest_.point_mm;
  Vec3 along = rel - rel.dot(up) * up;
  if (along.norm() < 1e-6) along = end.rot.col(0) - end.rot.col(0).dot(up) * up;  // standing still
  const Vec3 travel = along.normalized();
  out.ahead_mm = rel.dot(travel);

  // Fit over about as much of the path as the prediction reaches beyond it: a short stretch when
  // slow (less bias where the curvature changes), a long one when fast (less noise). A surface
  // that curves faster than that can describe: halve it, down to window_min_mm.
  double window_mm = std::clamp(out.ahead_mm, params_.window_min_mm, params_.window_mm);
  // The fit's curvature is extrapolated no further than it has held behind, nor than where a
  // curvature changing as fast as the fastest change seen would leave it max_change_error_deg off.
  const double change = turns_.fastest_change_per_mm2();
  const double change_mm = change > 0.0
                               ? std::sqrt(2.0 * deg_to_rad(params_.max_change_error_deg) / change)
                               : std::numeric_limits<double>::infinity();
  const double curve_mm = std::min(turns_.held_mm(), change_mm);
  SurfacePrediction surface =
      fit_.predict(newest_.point_mm, travel, up, out.ahead_mm, window_mm, curve_mm);
  while ((surface.status == SurfaceFitStatus::poor_heights ||
          surface.status == SurfaceFitStatus::inconsistent_normals) &&
         window_mm / 2.0 >= params_.window_min_mm) {
    window_mm /= 2.0;
    surface = fit_.predict(newest_.point_mm, travel, up, out.ahead_mm, window_mm, curve_mm);
  }
  out.fit = surface.status;
  out.rms_residual_mm = surface.rms_residual_mm;
  out.rms_normal_error_deg = surface.rms_normal_error_deg;
  out.span_mm = surface.span_mm;
  out.curvature_per_mm = turns_.rate_per_mm();
  out.curvature_seen_per_mm = turns_.sharpest_per_mm();
  out.curvature_change_per_mm2 = change;
  if (!surface.ok()) {
    out.status = PredictionStatus::fit_refused;
    return out;
  }
  SurfacePrediction at_end =
      fit_.predict(newest_.point_mm, travel, up, (end.mid_mm - newest_.point_mm).dot(travel),
                   window_mm, curve_mm);
  cap_turn(surface, out.ahead_mm);
  cap_turn(at_end, (end.mid_mm - newest_.point_mm).dot(travel));
  const auto readings = [&end](const Vec3& tool_mid, const SurfacePrediction& sp, double& dz,
                               double& theta_x, double& theta_y) {
    const Vec3& n = sp.normal;
    const double axis_cos = -end.rot.col(2).dot(n);
    if (axis_cos < min_axis_cos) return false;
    dz = (tool_mid - sp.point_mm).dot(n) / axis_cos;
    const Vec3 n_tool = end.rot.transpose() * n;
    theta_y = rad_to_deg(std::asin(std::clamp(-n_tool.x(), -1.0, 1.0)));
    theta_x = rad_to_deg(std::atan2(n_tool.y(), -n_tool.z()));
    return true;
  };
  if (!readings(mid, surface, out.dz_mm, out.theta_x_deg, out.theta_y_deg) ||
      !readings(end.mid_mm, at_end, out.dz_end_mm, out.theta_x_end_deg, out.theta_y_end_deg)) {
    out.status = PredictionStatus::tool_off_normal;
    return out;
  }
  out.status = PredictionStatus::ok;
  return out;
}

}  // namespace contourd::prediction
