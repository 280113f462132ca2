#include "contourd/cell/sim/run_end.hpp"

#include <cmath>
#include <limits>

#include "contourd/cell/sim/surface.hpp"

namespace contourd::cell {

const char* to_string(EndReason r) {
  switch (r) {
    case EndReason::running:
      return "running";
    case EndReason::duration_over:
      return "the scenario's duration is over";
    case EndReason::far_end:
      return "the plate reached the far end of the surface";
    case EndReason::left_surface:
      return "the plate left the surface";
    case EndReason::collision:
      return "motion supervision stopped the robot (the tool was pressed against the surface)";
    case EndReason::client_closed:
      return "the client disconnected";
    case EndReason::program_stopped:
      return "the RAPID program stopped";
  }
  return "unknown";
}

const char* to_code(EndReason r) {
  switch (r) {
    case EndReason::running:
      return "running";
    case EndReason::duration_over:
      return "duration";
    case EndReason::far_end:
      return "far_end";
    case EndReason::left_surface:
      return "left_surface";
    case EndReason::collision:
      return "collision";
    case EndReason::client_closed:
      return "client_closed";
    case EndReason::program_stopped:
      return "program_stopped";
  }
  return "unknown";
}

const char* to_string(PlannedEnd p) { return p == PlannedEnd::duration ? "duration" : "far_end"; }

bool completes(PlannedEnd planned, EndReason reason) {
  return planned == PlannedEnd::duration ? reason == EndReason::duration_over
                                         : reason == EndReason::far_end;
}

const char* to_string(SurfaceEdge e) {
  switch (e) {
    case SurfaceEdge::x_min:
      return "x_min";
    case SurfaceEdge::x_max:
      return "x_max";
    case SurfaceEdge::y_min:
      return "y_min";
    case SurfaceEdge::y_max:
      return "y_max";
  }
  return "unknown";
}

SurfaceEdge far_edge(const Surface& surface, std::array<double, 2> start_mm,
                     std::optional<std::array<double, 2>> direction_xy) {
  const double x = start_mm[0], y = start_mm[1];
  if (!direction_xy) {
    SurfaceEdge best = SurfaceEdge::x_max;
    double farthest = surface.x_max() - x;
    const auto consider = [&](SurfaceEdge e, double d) {
      if (d > farthest) farthest = d, best = e;
    };
    consider(SurfaceEdge::x_min, x - surface.x_min());
    consider(SurfaceEdge::y_max, surface.y_max() - y);
    consider(SurfaceEdge::y_min, y - surface.y_min());
    return best;
  }
  // The first edge the ray meets: the smallest positive distance along it.
  const double dx = (*direction_xy)[0], dy = (*direction_xy)[1];
  constexpr double inf = std::numeric_limits<double>::infinity();
  constexpr double tiny = 1e-12;
  const double tx = dx > tiny    ? (surface.x_max() - x) / dx
                    : dx < -tiny ? (surface.x_min() - x) / dx
                                 : inf;
  const double ty = dy > tiny    ? (surface.y_max() - y) / dy
                    : dy < -tiny ? (surface.y_min() - y) / dy
                                 : inf;
  if (tx <= ty) return dx > 0 ? SurfaceEdge::x_max : SurfaceEdge::x_min;
  return dy > 0 ? SurfaceEdge::y_max : SurfaceEdge::y_min;
}

}  // namespace contourd::cell
