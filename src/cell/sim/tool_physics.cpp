#include "contourd/cell/sim/tool_physics.hpp"

#include <ctime>

#include <mujoco/mujoco.h>

#include <cstring>

#include "mjcf.hpp"
#include "plate_collision.hpp"

namespace contourd::cell {
namespace {

constexpr double mm_per_m = 1000.0;
constexpr double min_contact_force_N = 0.1;

/// The model file name inside MuJoCo's virtual file system.
constexpr const char* model_name = "contour-cell.xml";

}  // namespace

util::Result<std::unique_ptr<ToolPhysics>> ToolPhysics::create(const Surface& surface,
                                                               const ToolModel& model,
                                                               const Pose& flange) {
  std::unique_ptr<ToolPhysics> p(new ToolPhysics(surface));
  const HeightGrid grid = surface.height_grid(model.physics.hfield_spacing_mm);
  const HfieldPlacement placement = place_hfield(grid);
  p->mjcf_ = build_mjcf(model.tool, model.physics, grid, placement);

  // mj_loadXML reads from a file; a virtual file system keeps the model in memory.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const int size = static_cast<int>(p->mjcf_.size());
  if (mj_makeEmptyFileVFS(vfs.get(), model_name, size) != 0) {
    return util::fail("MuJoCo: cannot create the in-memory model file");
  }
  const int index = mj_findFileVFS(vfs.get(), model_name);
  std::memcpy(vfs->filedata[index], p->mjcf_.data(), p->mjcf_.size());
  char error[1000] = "";
  p->m_ = mj_loadXML(model_name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (p->m_ == nullptr) return util::fail(std::string("MuJoCo rejected the tool model: ") + error);

  // Elevations, normalised to 0..1 of the hfield's elevation scale.
  const double z_min_mm = placement.z_min_m * mm_per_m;
  const double range_mm = placement.elevation_m * mm_per_m;
  for (std::size_t i = 0; i < grid.z_mm.size(); ++i) {
    p->m_->hfield_data[i] = static_cast<float>((grid.z_mm[i] - z_min_mm) / range_mm);
  }

  // The plate's face collides with the exact surface (plate_contact.hpp), the height field
  // only bounds where the surface is.
  if (!register_plate_surface(p->m_, &p->surface_)) {
    return util::fail("MuJoCo: more tool models at once than the plate's collision registry holds");
  }
  p->registered_ = true;

  p->d_ = mj_makeData(p->m_);
  if (p->d_ == nullptr) return util::fail("MuJoCo: cannot allocate the simulation data");
  p->surface_geom_ = mj_name2id(p->m_, mjOBJ_GEOM, "surface");
  p->flange_body_ = mj_name2id(p->m_, mjOBJ_BODY, "flange");
  p->plate_body_ = mj_name2id(p->m_, mjOBJ_BODY, "plate");
  p->joint_dz_ = mj_name2id(p->m_, mjOBJ_JOINT, "dz");
  p->qpos_dz_ = p->m_->jnt_qposadr[p->joint_dz_];
  p->dof_dz_ = p->m_->jnt_dofadr[p->joint_dz_];
  p->qpos_theta_x_ = p->m_->jnt_qposadr[mj_name2id(p->m_, mjOBJ_JOINT, "theta_x")];
  p->qpos_theta_y_ = p->m_->jnt_qposadr[mj_name2id(p->m_, mjOBJ_JOINT, "theta_y")];
  const int flange_joint = mj_name2id(p->m_, mjOBJ_JOINT, "flange");
  p->qpos_flange_ = p->m_->jnt_qposadr[flange_joint];
  p->dof_flange_ = p->m_->jnt_dofadr[flange_joint];
  // The robot holds its flange up: gravity on the heavy flange body is cancelled, so that the
  // tool feels its own weight only.
  p->d_->xfrc_applied[6 * p->flange_body_ + 2] = -p->m_->opt.gravity[2] * flange_mass_kg;
  p->d_->ctrl[mj_name2id(p->m_, mjOBJ_ACTUATOR, "pneumatic")] = model.tool.force_N;

  // Start square, at mid stroke, with the flange where the robot stands, at rest.
  p->prescribe_flange(flange, flange);
  p->last_flange_ = flange;
  mj_forward(p->m_, p->d_);
  return p;
}

ToolPhysics::~ToolPhysics() {
  if (registered_) unregister_plate_surface(m_);
  if (d_ != nullptr) mj_deleteData(d_);
  if (m_ != nullptr) mj_deleteModel(m_);
}

void ToolPhysics::step(const Pose& flange) {
  prescribe_flange(last_flange_, flange);
  last_flange_ = flange;
  timespec before{};
  timespec after{};
  clock_gettime(CLOCK_MONOTONIC, &before);  // the vDSO: no system call per step
  mj_step(m_, d_);
  // mj_step leaves the bodies' poses where the step began; the joints have moved on. Poses at
  // the joints' new positions, so that what is read after a step is one instant.
  mj_kinematics(m_, d_);
  clock_gettime(CLOCK_MONOTONIC, &after);
  step_wall_s_ += static_cast<double>(after.tv_sec - before.tv_sec) +
                  static_cast<double>(after.tv_nsec - before.tv_nsec) * 1e-9;
  ++steps_taken_;
}

void ToolPhysics::prescribe_flange(const Pose& from, const Pose& to) {
  // The free joint at `from` with the velocity that takes it to `to` in one step: the tool's
  // joints then see the robot's motion as motion, not as a jump. (MuJoCo's quaternions are
  // scalar first, like RAPID's orient.)
  const double dt = m_->opt.timestep;
  double* q = d_->qpos + qpos_flange_;
  double* v = d_->qvel + dof_flange_;
  const mjtNum q_from[4] = {from.rot.q1, from.rot.q2, from.rot.q3, from.rot.q4};
  const mjtNum q_to[4] = {to.rot.q1, to.rot.q2, to.rot.q3, to.rot.q4};
  for (int i = 0; i < 3; ++i) {
    q[i] = from.trans[i] / mm_per_m;
    v[i] = (to.trans[i] - from.trans[i]) / mm_per_m / dt;
  }
  for (int i = 0; i < 4; ++i) q[3 + i] = q_from[i];
  // The turn from `from` to `to` in the flange's own frame (q_from * turn = q_to), per second:
  // a free joint's angular velocity is in its body's frame.
  mjtNum turn[3];
  mju_subQuat(turn, q_to, q_from);
  for (int i = 0; i < 3; ++i) v[3 + i] = turn[i] / dt;
}

JointPositions ToolPhysics::joints() const {
  return {d_->qpos[qpos_dz_] * mm_per_m, rad_to_deg(d_->qpos[qpos_theta_x_]),
          rad_to_deg(d_->qpos[qpos_theta_y_])};
}

PlateContact ToolPhysics::contact() const {
  PlateContact c;
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& con = d_->contact[i];
    const int other = con.geom1 == surface_geom_   ? con.geom2
                      : con.geom2 == surface_geom_ ? con.geom1
                                                   : -1;
    if (other < 0 || m_->geom_bodyid[other] != plate_body_) continue;
    mjtNum force[6];
    mj_contactForce(m_, d_, i, force);
    c.normal_force_N += force[0];
    for (int k = 0; k < 3; ++k) c.centre_of_pressure_mm[k] += force[0] * con.pos[k] * mm_per_m;
    ++c.points;
  }
  c.touching = c.normal_force_N > min_contact_force_N;
  if (c.normal_force_N > 0.0) c.centre_of_pressure_mm /= c.normal_force_N;
  return c;
}

double ToolPhysics::shaft_force_N() const {
  // Generalized forces on the dz joint from the flange's side, + pushing the shaft out: their
  // reaction presses the flange back. The end stop is the joint's limit constraint rows.
  double limit = 0.0;
  const bool sparse = mj_isSparse(m_) != 0;
  for (int i = 0; i < d_->nefc; ++i) {
    if (d_->efc_type[i] != mjCNSTR_LIMIT_JOINT || d_->efc_id[i] != joint_dz_) continue;
    const double j = sparse ? d_->efc_J[d_->efc_J_rowadr[i]] : d_->efc_J[i * m_->nv + dof_dz_];
    limit += j * d_->efc_force[i];
  }
  return d_->qfrc_actuator[dof_dz_] + d_->qfrc_passive[dof_dz_] + limit;
}

Pose ToolPhysics::body_pose(int body) const {
  Pose p;
  for (int i = 0; i < 3; ++i) p.trans[i] = d_->xpos[3 * body + i] * mm_per_m;
  const double* q = d_->xquat + 4 * body;
  p.rot = {q[0], q[1], q[2], q[3]};
  return p;
}

Pose ToolPhysics::plate_pose() const { return body_pose(plate_body_); }
Pose ToolPhysics::flange_pose() const { return body_pose(flange_body_); }
double ToolPhysics::time_s() const { return d_->time; }
double ToolPhysics::timestep_s() const { return m_->opt.timestep; }

}  // namespace contourd::cell
