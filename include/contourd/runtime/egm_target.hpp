#pragma once
// The EGM link's pose arithmetic (io::EgmTargetModel) done with the control room's conventions:
// a command's step is control::apply_step on the fixed tool, status orientations are
// control::euler_zyx_deg. The daemon hands one to io::EgmRobotLink::open.
#include "contourd/io/egm_robot_link.hpp"

namespace contourd::runtime {

class EgmTarget final : public io::EgmTargetModel {
 public:
  io::EgmPose step(const io::EgmPose& planned,
                   const protocol::CommandFrame& command) const override;
  std::array<double, 3> euler_zyx_deg(const protocol::egm::Quaternion& q) const override;
};

}  // namespace contourd::runtime
