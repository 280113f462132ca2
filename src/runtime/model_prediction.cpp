#include "model_prediction.hpp"

#include <algorithm>

namespace contourd::runtime {

ModelPrediction::ModelPrediction(const config::Config& cfg)
    : predictor_(cfg.prediction, cfg.robot.interface == config::RobotInterface::egm
                                     ? prediction::StatusPoses::egm_feedback
                                     : prediction::StatusPoses::socket_targets),
      egm_(cfg.robot.interface == config::RobotInterface::egm),
      robot_clock_(cfg.sync.source == config::SyncSource::robot),
      delay_ns_(util::seconds_to_ns(cfg.cycle.sync_delay_s)),
      period_s_(cfg.cycle.period_s) {}

// Each new status frame's target anchors the commanded path.
void ModelPrediction::observe_status(const io::RobotLink& link, util::Nanos run_time_ns,
                                     util::Nanos t_sync_ns) {
  run_time_ns_ = run_time_ns;
  t_sync_ns_ = t_sync_ns;
  const io::LinkStats& ls = link.stats();
  if (ls.status_frames == status_frames_seen_) return;
  status_frames_seen_ = ls.status_frames;
  const io::StatusEvent& st = link.latest_status();
  // A watchdog stop re-anchors the module's path where the robot stands (CRobT): start over.
  if ((st.frame.flags & protocol::status_watchdog) != 0) predictor_.reset();
  const double t_s = run_seconds(st.t_ns, 0);
  predictor_.robot_target(
      st.frame.seq, control::Vec3(st.frame.x_mm, st.frame.y_mm, st.frame.z_mm),
      control::from_euler_zyx_deg(st.frame.ez_deg, st.frame.ey_deg, st.frame.ex_deg), t_s);
  // EGM: the measured pose is where the tool is, now: the path frame, servo lag and all.
  if (egm_) {
    predictor_.robot_path(
        st.frame.seq, control::Vec3(st.frame.x_mm, st.frame.y_mm, st.frame.z_mm),
        control::from_euler_zyx_deg(st.frame.ez_deg, st.frame.ey_deg, st.frame.ex_deg), t_s);
    return;
  }
  // Protocol v1.1: where the planner was as the status went out (read just before it was sent,
  // so the status's arrival times it too): one measurement of the robot's lag.
  if (st.has_path) {
    predictor_.robot_path(
        st.path.seq, control::Vec3(st.path.x_mm, st.path.y_mm, st.path.z_mm),
        control::from_euler_zyx_deg(st.path.ez_deg, st.path.ey_deg, st.path.ex_deg), t_s);
  }
}

void ModelPrediction::observe_reading(const io::SensorRead& read, util::Nanos t_read_ns) {
  // Off, nothing is predicted: the surface under the tool is not needed.
  if (!predictor_.params().enabled || read.fault != io::SensorFault::none) return;
  const io::ToolReading& r = read.reading;
  predictor_.observe(r.dz_mm, r.theta_x_deg, r.theta_y_deg, run_seconds(t_read_ns, delay_ns_));
}

prediction::ToolPrediction ModelPrediction::predict() const {
  // This cycle's tangential step is about the last one's (it scales with s, computed after).
  return predictor_.predict(step_tool_mm_);
}

void ModelPrediction::control_computed(const control::ControlOutput& out) {
  step_tool_mm_ = out.v_mm_s * (out.s * period_s_);
}

void ModelPrediction::command_sent(const protocol::CommandFrame& f, std::uint32_t seq,
                                   util::Nanos t_send_ns) {
  if ((f.flags & protocol::flag_stop) != 0) {
    predictor_.reset();  // the module stops and starts again from where the robot stands
    return;
  }
  predictor_.command_sent(
      seq,
      prediction::ChainStep{f.ddx_mm, f.ddy_mm, f.ddz_mm, f.dz_mm, f.dtheta_x_deg, f.dtheta_y_deg,
                            (f.flags & protocol::flag_motion) != 0},
      run_seconds(t_send_ns, delay_ns_));
}

double ModelPrediction::lag_ms() const {
  if (!predictor_.params().enabled) return -1.0;
  return std::max(-1.0, predictor_.lag_s() * 1000.0);
}

double ModelPrediction::robot_lag_ms() const {
  const prediction::LagEstimate& measured = predictor_.lag_estimate();
  if (!measured.known()) return -1.0;
  return (measured.lag_s() + predictor_.params().servo_lag_s) * 1000.0;
}

}  // namespace contourd::runtime
