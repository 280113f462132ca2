#pragma once
// What the predictive model (ToolPredictor) says about the moment this cycle's command will have
// executed: the predicted readings the law takes (control::PredictedReadings), whether they can
// be used, and, for telemetry, how good the fit behind them is.
#include <cstdint>
#include <optional>

#include "contourd/control/predicted_readings.hpp"
#include "contourd/prediction/surface_fit_status.hpp"

namespace contourd::prediction {

enum class PredictionStatus : std::uint8_t {
  off,              ///< prediction disabled
  no_robot_target,  ///< no status frame since the last reset: the commanded path is unknown
  lag_unmeasured,   ///< lag_source robot: no path frame located on the path yet
  history_short,    ///< the commanded path does not yet reach back one lag
  fit_refused,      ///< SurfaceFit refused (its status says why)
  tool_off_normal,  ///< the tool axis more than 60 deg from the predicted normal
  end_stop,         ///< a reading at or near an end stop within the last lag: not a surface sample
  ok,
};

/// The predicted readings (filled as far as the model got, also when it did not get to ok) and
/// how the model came by them. The readings are a private base: a ToolPrediction does not pass
/// for readings the law may use (it would, silently, into ControlInput::prediction); readings()
/// says when it may.
struct ToolPrediction : private control::PredictedReadings {
  PredictionStatus status = PredictionStatus::off;
  SurfaceFitStatus fit = SurfaceFitStatus::too_few_samples;
  using PredictedReadings::ahead_mm;
  using PredictedReadings::curvature_change_per_mm2;
  using PredictedReadings::curvature_per_mm;
  using PredictedReadings::curvature_seen_per_mm;
  using PredictedReadings::dz_end_mm;
  using PredictedReadings::dz_mm;
  using PredictedReadings::lag_s;
  using PredictedReadings::theta_x_deg;
  using PredictedReadings::theta_x_end_deg;
  using PredictedReadings::theta_y_deg;
  using PredictedReadings::theta_y_end_deg;
  double rms_residual_mm = 0.0;  ///< the fit's quality (SurfacePrediction)
  double rms_normal_error_deg = 0.0;
  double span_mm = 0.0;  ///< how much of the path the fit has seen

  bool ok() const { return status == PredictionStatus::ok; }
  /// What the law takes: the readings when ok, else none (the paper's law).
  std::optional<control::PredictedReadings> readings() const {
    if (!ok()) return std::nullopt;
    return static_cast<const control::PredictedReadings&>(*this);
  }
};

/// "ok", "off", ..., or the fit's reason when it refused ("too_few_samples", ...).
const char* to_string(const ToolPrediction& p);

}  // namespace contourd::prediction
