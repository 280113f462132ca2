#pragma once
// What the predictive law takes from the predictive model (the prediction room's ToolPredictor):
// the tool's readings predicted for the moment this cycle's command has executed, and what the
// motion priority needs to know about how far ahead that is. Plain values: the law does not see
// how they were predicted.
namespace contourd::control {

struct PredictedReadings {
  /// The readings once this cycle's command has executed, its corrections not applied.
  double dz_mm = 0.0;
  double theta_x_deg = 0.0;
  double theta_y_deg = 0.0;
  /// The same at the end of the commanded path, before this cycle's tangential step: the error
  /// the commands in flight leave (the rest, above, is what this cycle's step adds to it).
  double dz_end_mm = 0.0;
  double theta_x_end_deg = 0.0;
  double theta_y_end_deg = 0.0;
  double lag_s = 0.0;                  ///< the lag in use (measured or configured)
  double ahead_mm = 0.0;               ///< from the newest contact to the predicted point
  double curvature_per_mm = 0.0;       ///< the fitted profile's, newest contact and ahead
  double curvature_seen_per_mm = 0.0;  ///< ... at the newest contact
  /// The fastest change of the curvature along the path seen since the start (rad/mm per mm).
  double curvature_change_per_mm2 = 0.0;
};

}  // namespace contourd::control
