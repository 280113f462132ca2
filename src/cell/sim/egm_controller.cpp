#include "contourd/cell/sim/egm_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace contourd::cell {
namespace {

/// Slack on time comparisons (the sample rate in ms against the 1 ms step clock).
constexpr double time_epsilon_s = 1e-6;
constexpr int the_id = 1;

}  // namespace

std::string EgmController::get_id(int& id) {
  if (id == the_id && id_taken_) return "";  // the variable holds the identity already
  if (id_taken_) return "EGMGetId: the controller's EGM identity is taken (EGMReset it first)";
  id_taken_ = true;
  id = the_id;
  return "";
}

void EgmController::reset(int id) {
  if (id != the_id || !id_taken_) return;  // resetting an identity never taken is no error
  if (running()) end_run(EgmRunEnd::reset);
  id_taken_ = false;
  set_up_ = false;
  streaming_ = false;
  state_ = EgmState::disconnected;
}

EgmState EgmController::state(int id) const {
  return id == the_id && id_taken_ ? state_ : EgmState::disconnected;
}

std::string EgmController::setup(int id, double comm_timeout_s) {
  if (id != the_id || !id_taken_) return "EGMSetupUC: no identity from EGMGetId";
  if (running()) return "EGMSetupUC: EGM is running";
  comm_timeout_s_ = comm_timeout_s;
  set_up_ = true;
  state_ = EgmState::disconnected;
  return "";
}

std::string EgmController::activate(int id, const EgmActivation& activation, double t_s) {
  if (id != the_id || !id_taken_ || !set_up_) return "EGMActPose: no EGMSetupUC for this identity";
  if (running()) return "EGMActPose: EGM is running";
  activation_ = activation;
  state_ = EgmState::connected;
  motion_.set_tcp_z_mm(activation.tcp_z_mm);
  reference_tcp_ = pose_mult(motion_.planned_flange(), tool_frame(activation.tcp_z_mm));
  have_reference_ = false;
  if (activation.stream_start && !streaming_) {
    streaming_ = true;
    next_message_s_ = t_s;
  }
  return "";
}

std::string EgmController::run(int id, const EgmRunOptions& options, double t_s) {
  if (id != the_id || !id_taken_ || state_ == EgmState::disconnected) {
    return "EGMRunPose: no EGMActPose for this identity";
  }
  if (running()) return "EGMRunPose: EGM is running already";
  for (std::size_t a = 0; a < egm_axes; ++a) {
    if (options.axes[a] && !activation_.limits[a]) {
      return "EGMRunPose: an axis selected for convergence has no egm_minmax in EGMActPose";
    }
  }
  run_ = options;
  state_ = EgmState::running;
  last_end_ = EgmRunEnd::none;
  run_start_s_ = t_s;
  last_reference_s_ = t_s;
  converged_since_s_.reset();
  start_flange_ = motion_.planned_flange();
  filtered_flange_ = start_flange_;
  reference_tcp_ = pose_mult(start_flange_, tool_frame(activation_.tcp_z_mm));
  have_reference_ = false;
  if (!streaming_) {
    streaming_ = true;
    next_message_s_ = t_s;
  }
  motion_.guide(filtered_flange_);
  return "";
}

std::string EgmController::stop(int id) {
  if (id != the_id || !id_taken_) return "EGMStop: no identity from EGMGetId";
  if (running()) end_run(EgmRunEnd::stopped);
  return "";
}

void EgmController::end_run(EgmRunEnd why) {
  state_ = EgmState::connected;
  last_end_ = why;
  motion_.release();  // EGM_STOP_HOLD
  if (why == EgmRunEnd::comm_timeout) streaming_ = false;
}

void EgmController::take_reference(const Pose& tcp, std::uint32_t seqno, double t_s) {
  if (!running()) {
    ++references_ignored_;
    return;
  }
  reference_tcp_ = Pose{tcp.trans, n_orient(tcp.rot)};
  reference_seqno_ = seqno;
  have_reference_ = true;
  last_reference_s_ = t_s;
  ++references_taken_;
}

Pose EgmController::measured_tcp() const {
  return pose_mult(motion_.executed_flange(), tool_frame(activation_.tcp_z_mm));
}

bool EgmController::converged() const {
  const Pose measured = measured_tcp();
  const Vec3 d = reference_tcp_.trans - measured.trans;
  const EulerZyxDeg r = euler_zyx(orient_mult(orient_inv(measured.rot), reference_tcp_.rot));
  const std::array<double, egm_axes> deviation{d.x(), d.y(), d.z(), r.ex, r.ey, r.ez};
  for (std::size_t a = 0; a < egm_axes; ++a) {
    if (!run_.axes[a]) continue;
    const EgmLimit& l = *activation_.limits[a];
    if (deviation[a] < l.min || deviation[a] > l.max) return false;
  }
  return true;
}

void EgmController::step(double t_s) {
  if (!running()) return;
  if (t_s - last_reference_s_ > comm_timeout_s_ + time_epsilon_s) {
    end_run(EgmRunEnd::comm_timeout);
    return;
  }
  if (converged()) {
    if (!converged_since_s_) converged_since_s_ = t_s;
    if (t_s - *converged_since_s_ >= run_.cond_time_s - time_epsilon_s) {
      end_run(EgmRunEnd::converged);
      return;
    }
  } else {
    converged_since_s_.reset();
  }
  // The reference as a flange pose, ramped in from where the run started, then low-passed.
  Pose target = pose_mult(reference_tcp_, pose_inv(tool_frame(activation_.tcp_z_mm)));
  if (run_.ramp_in_s > 0.0) {
    const double ramp = std::clamp((t_s - run_start_s_) / run_.ramp_in_s, 0.0, 1.0);
    target = interpolate(start_flange_, target, ramp);
  }
  const double f = activation_.lp_filter_hz;
  const double alpha = f > 0.0 ? 1.0 - std::exp(-2.0 * std::numbers::pi * f * dt_s_) : 1.0;
  filtered_flange_ = interpolate(filtered_flange_, target, alpha);
  motion_.guide(filtered_flange_);
}

std::optional<EgmRobotState> EgmController::message_due(double t_s) {
  if (!streaming_ || t_s + time_epsilon_s < next_message_s_) return std::nullopt;
  next_message_s_ += activation_.sample_rate_s;
  if (next_message_s_ <= t_s) next_message_s_ = t_s + activation_.sample_rate_s;
  return message_now(t_s);
}

EgmRobotState EgmController::message_now(double t_s) {
  EgmRobotState s;
  s.seqno = ++seqno_;
  s.t_s = t_s;
  s.feedback_tcp = measured_tcp();
  s.planned_tcp = have_reference_ || running()
                      ? reference_tcp_
                      : pose_mult(motion_.planned_flange(), tool_frame(activation_.tcp_z_mm));
  s.running = running();
  s.convergence_met = running() && converged();
  return s;
}

}  // namespace contourd::cell
