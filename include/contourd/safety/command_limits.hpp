#pragma once
// The limits on what contourd may tell the robot, as configured (`safety.*` in
// config/contourd.yaml) plus the one that no configuration can lift. CommandLimiter applies them.
#include <array>

namespace contourd::safety {

/// No command ever asks the robot for more than this translation speed (step / move time), nor
/// may motion.v_max_mm_s exceed it; the RAPID program rejects faster steps too (SPEED_MAX_MM_S).
inline constexpr double hard_speed_cap_mm_s = 250.0;

/// Which clocks bound how far the commanded pose moves per second (safety.elapsed_clock).
enum class ElapsedClock {
  pc_and_robot,  ///< the PC's monotonic clock and the robot's own, whichever is stricter
  robot,         ///< the robot's alone: for a simulated robot that runs faster than the wall
                 ///< clock (the virtual cell in lockstep); needs sync.source: robot
};

struct CommandLimits {
  double max_step_mm = 20.0;         ///< per-cycle translation |(ddx, ddy, ddz)|
  double max_rotation_step_deg = 3;  ///< per-cycle |dtheta_x|, |dtheta_y|
  /// Workspace box for the accumulated motion from where the robot stood at connection, in the
  /// tool frame of that pose, mm: [min, max] per axis. The default lies inside the RAPID modules'
  /// own bound (MAX_OFFSET_MM, 500 mm on each base axis) whatever the start orientation: its
  /// farthest corner plus the modules' dz range (12 mm) is within 500 mm of the start.
  std::array<double, 2> workspace_x_mm{-460.0, 460.0};
  std::array<double, 2> workspace_y_mm{-125.0, 125.0};
  std::array<double, 2> workspace_z_mm{-100.0, 100.0};
  ElapsedClock elapsed_clock = ElapsedClock::pc_and_robot;

  bool operator==(const CommandLimits&) const = default;
};

}  // namespace contourd::safety
