#pragma once
// MuJoCo 2.2.2 simulation of the compliant tool on the surface (model: mjcf.hpp). The robot's
// executed flange pose prescribes the flange body's pose and velocity; step() advances one
// physics time step. All poses in
// and out are in the robot base frame, mm. No allocation after create().
#include <memory>
#include <string>

#include "contourd/cell/geometry/pose.hpp"
#include "contourd/cell/sim/cell_params.hpp"
#include "contourd/cell/sim/surface.hpp"
#include "contourd/util/result.hpp"

struct mjModel_;
struct mjData_;

namespace contourd::cell {

/// The three joint positions: what the potentiometers measure.
struct JointPositions {
  double dz_mm = 0.0;
  double theta_x_deg = 0.0;
  double theta_y_deg = 0.0;
};

struct PlateContact {
  bool touching = false;  ///< total normal force above 0.1 N
  double normal_force_N = 0.0;
  int points = 0;
  /// Where the contact force acts: the contacts' positions weighted by their normal forces,
  /// base frame, mm (zero without force).
  Vec3 centre_of_pressure_mm = Vec3::Zero();
};

class ToolPhysics {
 public:
  /// Builds the model for `surface` with the robot flange at `flange`.
  static util::Result<std::unique_ptr<ToolPhysics>> create(const Surface& surface,
                                                           const ToolModel& model,
                                                           const Pose& flange);

  ~ToolPhysics();
  ToolPhysics(const ToolPhysics&) = delete;
  ToolPhysics& operator=(const ToolPhysics&) = delete;

  /// Puts the flange at `flange` and advances one time step.
  void step(const Pose& flange);

  JointPositions joints() const;
  PlateContact contact() const;
  /// The axial force the shaft puts on the flange (N, positive: pressing the robot back): the
  /// pneumatic force, the cylinder's damping and the end stop's reaction. What the robot's
  /// motors feel of the surface; an impact on the plate reaches it only through these.
  double shaft_force_N() const;
  /// The plate pivot (the physical TCP) and its frame: origin at the pivot, axes of the plate.
  Pose plate_pose() const;
  /// The flange as the physics has it (the flange body).
  Pose flange_pose() const;
  double time_s() const;
  double timestep_s() const;
  /// Wall time spent inside MuJoCo's step so far, s, and how many steps: where a lockstep run's
  /// time goes (contour-cell prints it at the end).
  double step_wall_s() const { return step_wall_s_; }
  unsigned long long steps_taken() const { return steps_taken_; }
  /// The model's MJCF text (for debugging and the README).
  const std::string& mjcf() const { return mjcf_; }

 private:
  explicit ToolPhysics(const Surface& surface) : surface_(surface) {}
  double step_wall_s_ = 0.0;
  unsigned long long steps_taken_ = 0;
  Pose body_pose(int body) const;
  void prescribe_flange(const Pose& from, const Pose& to);

  Surface surface_;  ///< what the plate's face collides with (plate_collision.hpp)
  bool registered_ = false;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  std::string mjcf_;
  int surface_geom_ = -1;
  int flange_body_ = -1;
  int plate_body_ = -1;
  int qpos_dz_ = -1, qpos_theta_x_ = -1, qpos_theta_y_ = -1;
  int joint_dz_ = -1, dof_dz_ = -1;
  int qpos_flange_ = -1, dof_flange_ = -1;
  Pose last_flange_;
};

}  // namespace contourd::cell
