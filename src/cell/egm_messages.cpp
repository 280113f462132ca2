#include "egm_messages.hpp"

#include <cmath>

#include "egm.pb.h"

namespace contourd::cell {
namespace {

void set_pose(abb::egm::EgmPose& out, const Pose& p) {
  out.mutable_pos()->set_x(p.trans.x());
  out.mutable_pos()->set_y(p.trans.y());
  out.mutable_pos()->set_z(p.trans.z());
  out.mutable_orient()->set_u0(p.rot.q1);
  out.mutable_orient()->set_u1(p.rot.q2);
  out.mutable_orient()->set_u2(p.rot.q3);
  out.mutable_orient()->set_u3(p.rot.q4);
}

void set_clock(abb::egm::EgmClock& out, double t_s) {
  const double sec = std::floor(t_s);
  out.set_sec(static_cast<std::uint64_t>(sec));
  out.set_usec(static_cast<std::uint64_t>(std::llround((t_s - sec) * 1e6)));
}

}  // namespace

std::vector<std::byte> encode_egm_robot(const EgmRobotState& s) {
  abb::egm::EgmRobot m;
  m.mutable_header()->set_seqno(s.seqno);
  m.mutable_header()->set_tm(static_cast<std::uint32_t>(std::llround(s.t_s * 1000.0)));
  m.mutable_header()->set_mtype(abb::egm::EgmHeader::MSGTYPE_DATA);
  set_pose(*m.mutable_feedback()->mutable_cartesian(), s.feedback_tcp);
  set_clock(*m.mutable_feedback()->mutable_time(), s.t_s);
  set_pose(*m.mutable_planned()->mutable_cartesian(), s.planned_tcp);
  set_clock(*m.mutable_planned()->mutable_time(), s.t_s);
  m.mutable_motorstate()->set_state(abb::egm::EgmMotorState::MOTORS_ON);
  m.mutable_mcistate()->set_state(s.running ? abb::egm::EgmMCIState::MCI_RUNNING
                                            : abb::egm::EgmMCIState::MCI_STOPPED);
  m.set_mciconvergencemet(s.convergence_met);
  m.mutable_rapidexecstate()->set_state(abb::egm::EgmRapidCtrlExecState::RAPID_RUNNING);
  std::vector<std::byte> bytes(m.ByteSizeLong());
  m.SerializeToArray(bytes.data(), static_cast<int>(bytes.size()));
  return bytes;
}

util::Result<EgmReference> decode_egm_sensor(std::span<const std::byte> bytes) {
  abb::egm::EgmSensor m;
  if (!m.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return util::fail("not an EgmSensor message (" + std::to_string(bytes.size()) + " bytes)");
  }
  if (!m.has_header() || m.header().mtype() != abb::egm::EgmHeader::MSGTYPE_CORRECTION) {
    return util::fail("an EgmSensor without a CORRECTION header");
  }
  if (!m.has_planned() || !m.planned().has_cartesian() || !m.planned().cartesian().has_pos() ||
      !m.planned().cartesian().has_orient()) {
    return util::fail("an EgmSensor without planned.cartesian pos and orient");
  }
  const auto& pos = m.planned().cartesian().pos();
  const auto& q = m.planned().cartesian().orient();
  EgmReference r;
  r.seqno = m.header().seqno();
  r.tcp = Pose{Vec3(pos.x(), pos.y(), pos.z()), Orient{q.u0(), q.u1(), q.u2(), q.u3()}};
  const double norm =
      std::sqrt(q.u0() * q.u0() + q.u1() * q.u1() + q.u2() * q.u2() + q.u3() * q.u3());
  if (!r.tcp.trans.allFinite() || !std::isfinite(norm) || std::abs(norm - 1.0) > 1e-3) {
    return util::fail(
        "an EgmSensor whose pose is not finite or whose quaternion is not a unit one");
  }
  return r;
}

}  // namespace contourd::cell
