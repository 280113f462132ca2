#pragma once
// How a run of the cell ends, and whether that is the end the scenario planned: a scenario that
// moves the tool is complete when the plate leaves the surface across its far edge (the path was
// traversed); one that holds the tool still is complete when its duration is over. Anything else
// (a collision, the program stopped, the client gone, the plate off a side edge) is a run cut
// short, whatever its figures say.
#include <array>
#include <cstdint>
#include <optional>

namespace contourd::cell {

class Surface;

enum class EndReason : std::uint8_t {
  running,
  duration_over,
  far_end,       ///< the plate left the surface across the far edge of its path
  left_surface,  ///< ... across another edge
  collision,
  client_closed,
  program_stopped  ///< an error no handler took stopped the RAPID program
};
/// A sentence for the log.
const char* to_string(EndReason r);
/// One word for summary.json: duration, far_end, left_surface, collision, client_closed,
/// program_stopped (running while the run goes on).
const char* to_code(EndReason r);

enum class PlannedEnd : std::uint8_t { duration, far_end };
const char* to_string(PlannedEnd p);  ///< "duration" or "far_end", as in a scenario file
/// True when `reason` is the end `planned`.
bool completes(PlannedEnd planned, EndReason reason);

enum class SurfaceEdge : std::uint8_t { x_min, x_max, y_min, y_max };
const char* to_string(SurfaceEdge e);

/// The edge a straight traverse from `start_mm` along `direction_xy` (base frame, any length)
/// leaves the surface through; without a direction (the operator's stick decides), the edge
/// farthest from the start.
SurfaceEdge far_edge(const Surface& surface, std::array<double, 2> start_mm,
                     std::optional<std::array<double, 2>> direction_xy);

}  // namespace contourd::cell
