#pragma once
// The cell's verdict on a run, written by contour-cell --result FILE as JSON for the scenario
// runner (tools/harness/summary.py): how the run ended, whether that was the planned end, and
// the ground truth over every physics step (step_truth.hpp). Keys are src/cell/README.md's
// "Result".
#include <string>

#include "contourd/cell/sim/run_end.hpp"
#include "contourd/cell/sim/step_truth.hpp"
#include "contourd/util/result.hpp"

namespace contourd::cell {

struct RunResult {
  EndReason end = EndReason::running;
  PlannedEnd planned_end = PlannedEnd::duration;
  SurfaceEdge far_edge = SurfaceEdge::x_max;
  double t_s = 0.0;
  TruthSpan truth;
};

std::string to_json(const RunResult& r);
/// Writes to_json(r) to `path`; fails when it could not be written.
util::Status write_run_result(const std::string& path, const RunResult& r);

}  // namespace contourd::cell
