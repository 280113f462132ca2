#pragma once
// The predictive mode (predictive_mode.hpp): the prediction room's ToolPredictor, told what the
// cycle saw on the run's clock (run_seconds) and reset where the robot starts its path over. Off
// (control.prediction.enabled false) it takes no readings and predicts nothing: the commanded
// path and the path frames still measure the robot's lag.
#include "contourd/prediction/tool_predictor.hpp"
#include "contourd/runtime/predictive_mode.hpp"

namespace contourd::runtime {

class ModelPrediction final : public PredictiveMode {
 public:
  explicit ModelPrediction(const config::Config& cfg);

  void restart() override { predictor_.reset(); }
  void observe_status(const io::RobotLink& link, util::Nanos run_time_ns,
                      util::Nanos t_sync_ns) override;
  void observe_reading(const io::SensorRead& read, util::Nanos t_read_ns) override;
  prediction::ToolPrediction predict() const override;
  void control_computed(const control::ControlOutput& out) override;
  void command_sent(const protocol::CommandFrame& frame, std::uint32_t seq,
                    util::Nanos t_send_ns) override;
  double lag_ms() const override;
  double robot_lag_ms() const override;

 private:
  /// An instant of this cycle on the run clock, seconds: the predictor's time base. On the
  /// robot's clock (sync.source: robot) only the robot's time and the configured delay count:
  /// the status is the sync, the reading and the command follow it by sync_delay_s, so that a
  /// lockstep run stays the same on an idle and a loaded machine. Otherwise the sync's time
  /// plus how long after it `t_ns` really was.
  double run_seconds(util::Nanos t_ns, util::Nanos robot_clock_offset_ns) const {
    const util::Nanos offset = robot_clock_ ? robot_clock_offset_ns : t_ns - t_sync_ns_;
    return static_cast<double>(run_time_ns_ + offset) * 1e-9;
  }

  prediction::ToolPredictor predictor_;
  bool egm_;              ///< robot.interface: egm (statuses are measured poses)
  bool robot_clock_;      ///< sync.source: robot
  util::Nanos delay_ns_;  ///< cycle.sync_delay_s
  double period_s_;
  util::Nanos run_time_ns_ = 0;  ///< this cycle's sync on the run clock ...
  util::Nanos t_sync_ns_ = 0;    ///< ... and on CLOCK_MONOTONIC
  std::uint64_t status_frames_seen_ = 0;
  control::Vec3 step_tool_mm_ = control::Vec3::Zero();  ///< the law's tangential step last cycle
};

}  // namespace contourd::runtime
