#pragma once
// The robot side of ABB's EGM messages (src/protocol/egm.proto), through libprotobuf: the cell
// writes EgmRobot and reads EgmSensor with the generated code, not with contourd's hand codec, so
// that a mistake in either shows up against the other.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "contourd/cell/geometry/pose.hpp"
#include "contourd/cell/sim/egm_controller.hpp"
#include "contourd/util/result.hpp"

namespace contourd::cell {

/// An EgmRobot (header DATA, feedBack and planned cartesian with their time, motors on, MCI state,
/// convergence, RAPID running).
std::vector<std::byte> encode_egm_robot(const EgmRobotState& state);

/// The reference an EgmSensor carries: its header's seqno and planned.cartesian as a pose.
struct EgmReference {
  std::uint32_t seqno = 0;
  Pose tcp;
};
/// The EgmSensor in `bytes`, or why it is not one the cell can take (no planned cartesian pose
/// with pos and orient, not a CORRECTION message, not decodable).
util::Result<EgmReference> decode_egm_sensor(std::span<const std::byte> bytes);

}  // namespace contourd::cell
