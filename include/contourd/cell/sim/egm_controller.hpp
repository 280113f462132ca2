#pragma once
// The robot controller's Externally Guided Motion (RobotWare option 689-1) in pose mode: what the
// RAPID instructions set up (rapid_egm.cpp) and what the cell steps each millisecond.
//
// - One EGM identity at a time: EGMGetId takes it, EGMReset frees it (disconnected).
// - EGMSetupUC names the UdpUc device (the cell's I/O configuration has the PC's) and the link
//   watchdog \CommTimeout; EGMActPose gives the tool, the convergence limits, the low-pass filter
//   (\LpFilter, Hz) and the sample rate (\SampleRate, ms): connected. Streaming starts there with
//   \StreamStart, else at EGMRunPose.
// - While streaming, an EgmRobot is due every sample rate of controller time: the measured TCP
//   (the servo's), the last accepted reference, whether the run is on and converged.
// - EGMRunPose starts the run (running): every EgmSensor is the TCP's reference in the base frame;
//   it is ramped in over \RampInTime, filtered by a first-order low-pass at \LpFilter Hz, and the
//   path is put there each step (MotionModel::guide); the servo follows with the preset's lag,
//   which for the egm preset is EGM's dead time (src/cell/presets/egm.yaml says where it comes
//   from).
// - The run ends when the convergence condition (the measured TCP within the limits of the
//   reference on every axis EGMRunPose selects) has held for \CondTime, by EGMStop, or with no
//   EgmSensor for \CommTimeout (EGMRunPose then raises ERR_UDPUC_COMM and the stream stops). The
//   path holds where it is (EGM_STOP_HOLD; EGM_STOP_RAMP_DOWN is not modelled).
// Not modelled: joints (so \MaxSpeedDeviation and \MaxPosDeviation are checked, not applied),
// \RampOutTime, \Offset, \PosCorrGain other than 1, frames other than the base frame.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "contourd/cell/geometry/pose.hpp"
#include "contourd/cell/sim/motion_model.hpp"

namespace contourd::cell {

enum class EgmState : std::uint8_t { disconnected = 1, connected = 2, running = 3 };

/// Why the last run ended.
enum class EgmRunEnd : std::uint8_t { none, converged, stopped, comm_timeout, reset };

/// A convergence limit: the deviation reference − measured on one axis within [min, max].
struct EgmLimit {
  double min = 0.0;
  double max = 0.0;
};

/// x, y, z (mm, base frame) and rx, ry, rz (deg, Euler ZYX of the rotation between them).
constexpr std::size_t egm_axes = 6;

struct EgmActivation {
  double tcp_z_mm = 0.0;  ///< the tool's TCP on the flange's z axis
  std::array<std::optional<EgmLimit>, egm_axes> limits{};
  double lp_filter_hz = 0.0;  ///< 0: no filter
  double sample_rate_s = 0.004;
  bool stream_start = false;
};

struct EgmRunOptions {
  std::array<bool, egm_axes> axes{};  ///< the axes whose convergence ends the run
  double cond_time_s = 0.0;
  double ramp_in_s = 0.0;
};

/// What one EgmRobot message carries (encoded by egm_messages.hpp).
struct EgmRobotState {
  std::uint32_t seqno = 0;
  double t_s = 0.0;  ///< controller time
  Pose feedback_tcp;
  Pose planned_tcp;
  bool running = false;
  bool convergence_met = false;
};

class EgmController {
 public:
  EgmController(MotionModel& motion, double dt_s) : motion_(motion), dt_s_(dt_s) {}

  // ---- the RAPID instructions (they raise; these return why not, or "") ----
  /// EGMGetId: the identity (one per controller here); "" or why not.
  std::string get_id(int& id);
  void reset(int id);
  EgmState state(int id) const;
  std::string setup(int id, double comm_timeout_s);
  std::string activate(int id, const EgmActivation& activation, double t_s);
  std::string run(int id, const EgmRunOptions& options, double t_s);
  std::string stop(int id);
  bool running() const { return state_ == EgmState::running; }
  EgmRunEnd last_end() const { return last_end_; }

  // ---- the cell ----
  /// A reference from the sensor (an EgmSensor's planned pose, the TCP in the base frame). Taken
  /// while running, otherwise only counted.
  void take_reference(const Pose& tcp, std::uint32_t seqno, double t_s);
  /// Link watchdog, convergence, ramp and filter: the path's place for this step.
  void step(double t_s);
  /// The EgmRobot due now, if one is (at most one per call).
  std::optional<EgmRobotState> message_due(double t_s);
  /// An EgmRobot now, outside the schedule (a lockstep clock's repeat while the PC starts).
  EgmRobotState message_now(double t_s);
  bool streaming() const { return streaming_; }
  /// The seqno of the last reference taken (0: none yet).
  std::uint32_t reference_seqno() const { return reference_seqno_; }
  const Pose& reference_tcp() const { return reference_tcp_; }
  std::uint64_t references_taken() const { return references_taken_; }
  std::uint64_t references_ignored() const { return references_ignored_; }

 private:
  void end_run(EgmRunEnd why);
  Pose measured_tcp() const;
  bool converged() const;

  MotionModel& motion_;
  double dt_s_;
  bool id_taken_ = false;
  EgmState state_ = EgmState::disconnected;
  bool set_up_ = false;
  double comm_timeout_s_ = 0.0;
  EgmActivation activation_;
  EgmRunOptions run_;
  EgmRunEnd last_end_ = EgmRunEnd::none;
  bool streaming_ = false;
  double next_message_s_ = 0.0;
  std::uint32_t seqno_ = 0;
  // The run.
  double run_start_s_ = 0.0;
  double last_reference_s_ = 0.0;
  std::optional<double> converged_since_s_;
  Pose start_flange_;     ///< where the path was when the run started (the ramp's origin)
  Pose filtered_flange_;  ///< the low-pass filter's output: the path
  Pose reference_tcp_;    ///< the last reference taken (or the planned TCP before any)
  std::uint32_t reference_seqno_ = 0;
  bool have_reference_ = false;
  std::uint64_t references_taken_ = 0;
  std::uint64_t references_ignored_ = 0;
};

}  // namespace contourd::cell
