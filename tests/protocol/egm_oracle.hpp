#pragma once
// The EGM codec's decode compared with libprotobuf's (the oracle), field by field: shared by
// tests/protocol/egm_codec_test.cpp and the fuzz target tests/fuzz/fuzz_egm_decoder.cpp.
#include <cmath>
#include <optional>
#include <string>

#include "contourd/protocol/egm.hpp"
#include "egm.pb.h"

namespace contourd::protocol::egm::oracle {

namespace detail {

inline void differ(std::string& out, const char* field) {
  if (!out.empty()) out += ", ";
  out += field;
}

template <class A, class B>
void compare(std::string& out, const char* field, bool ours_present, const A& ours, bool pb_present,
             const B& pb) {
  if (ours_present != pb_present) {
    differ(out, field);
  } else if (ours_present && !(static_cast<B>(ours) == pb)) {
    differ(out, field);
  }
}

/// Doubles compared bit for bit in meaning: -0 and 0 differ, NaN is never compared here (the
/// codec refuses it).
inline bool same(double a, double b) { return a == b && std::signbit(a) == std::signbit(b); }

inline void compare_pose(std::string& out, const char* field, const std::optional<Pose>& ours,
                         bool present, const abb::egm::EgmPose& pb) {
  if (ours.has_value() != present) return differ(out, field);
  if (!present) return;
  const bool pos_ok =
      ours->pos.has_value() == pb.has_pos() &&
      (!pb.has_pos() || (same(ours->pos->x, pb.pos().x()) && same(ours->pos->y, pb.pos().y()) &&
                         same(ours->pos->z, pb.pos().z())));
  const bool orient_ok =
      ours->orient.has_value() == pb.has_orient() &&
      (!pb.has_orient() ||
       (same(ours->orient->u0, pb.orient().u0()) && same(ours->orient->u1, pb.orient().u1()) &&
        same(ours->orient->u2, pb.orient().u2()) && same(ours->orient->u3, pb.orient().u3())));
  const bool euler_ok = ours->euler.has_value() == pb.has_euler() &&
                        (!pb.has_euler() || (same(ours->euler->x, pb.euler().x()) &&
                                             same(ours->euler->y, pb.euler().y()) &&
                                             same(ours->euler->z, pb.euler().z())));
  if (!pos_ok || !orient_ok || !euler_ok) differ(out, field);
}

inline bool finite(const abb::egm::EgmPose& p) {
  for (const double v :
       {p.pos().x(), p.pos().y(), p.pos().z(), p.orient().u0(), p.orient().u1(), p.orient().u2(),
        p.orient().u3(), p.euler().x(), p.euler().y(), p.euler().z()}) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace detail

/// The fields where the two decodes differ, comma separated; "" when they agree.
inline std::string differences(const RobotMessage& ours, const abb::egm::EgmRobot& pb) {
  using detail::compare;
  std::string out;
  const Header h = ours.header.value_or(Header{});
  if (ours.header.has_value() != pb.has_header()) detail::differ(out, "header");
  compare(out, "header.seqno", h.seqno.has_value(), h.seqno.value_or(0), pb.header().has_seqno(),
          pb.header().seqno());
  compare(out, "header.tm", h.tm_ms.has_value(), h.tm_ms.value_or(0), pb.header().has_tm(),
          pb.header().tm());
  compare(out, "header.mtype", h.mtype.has_value(),
          static_cast<int>(h.mtype.value_or(MessageType::undefined)), pb.header().has_mtype(),
          static_cast<int>(pb.header().mtype()));
  detail::compare_pose(out, "feedBack.cartesian", ours.feedback,
                       pb.has_feedback() && pb.feedback().has_cartesian(),
                       pb.feedback().cartesian());
  const Clock t = ours.feedback_time.value_or(Clock{});
  const bool pb_time = pb.has_feedback() && pb.feedback().has_time();
  compare(out, "feedBack.time.sec", ours.feedback_time.has_value(), t.sec, pb_time,
          pb.feedback().time().sec());
  compare(out, "feedBack.time.usec", ours.feedback_time.has_value(), t.usec, pb_time,
          pb.feedback().time().usec());
  detail::compare_pose(out, "planned.cartesian", ours.planned,
                       pb.has_planned() && pb.planned().has_cartesian(), pb.planned().cartesian());
  compare(out, "motorState", ours.motor_state.has_value(),
          static_cast<int>(ours.motor_state.value_or(MotorState::undefined)), pb.has_motorstate(),
          static_cast<int>(pb.motorstate().state()));
  compare(out, "mciState", ours.mci_state.has_value(),
          static_cast<int>(ours.mci_state.value_or(MciState::undefined)), pb.has_mcistate(),
          static_cast<int>(pb.mcistate().state()));
  compare(out, "rapidExecState", ours.rapid_exec_state.has_value(),
          static_cast<int>(ours.rapid_exec_state.value_or(RapidExecState::undefined)),
          pb.has_rapidexecstate(), static_cast<int>(pb.rapidexecstate().state()));
  compare(out, "mciConvergenceMet", ours.mci_convergence_met.has_value(),
          ours.mci_convergence_met.value_or(false), pb.has_mciconvergencemet(),
          pb.mciconvergencemet());
  return out;
}

/// Whether every pose value libprotobuf decoded is finite.
inline bool poses_finite(const abb::egm::EgmRobot& pb) {
  return detail::finite(pb.feedback().cartesian()) && detail::finite(pb.planned().cartesian());
}

/// The verdict on one datagram: "" when the codec agrees with libprotobuf (the same message when
/// both take it; a refusal of what libprotobuf takes only for a pose value that is not finite),
/// else what is wrong.
inline std::string judge(std::span<const std::byte> datagram) {
  abb::egm::EgmRobot pb;
  // ParseFromArray, without its log line on a missing required field.
  const bool oracle_ok =
      pb.ParsePartialFromArray(datagram.data(), static_cast<int>(datagram.size())) &&
      pb.IsInitialized();
  const auto ours = decode_robot(datagram);
  if (ours.message) {
    if (!oracle_ok) return "the codec took a datagram libprotobuf refuses";
    const std::string d = differences(*ours.message, pb);
    return d.empty() ? "" : "the decodes differ in " + d;
  }
  if (!oracle_ok) return "";
  if (ours.error != DecodeError::non_finite) {
    return std::string("the codec refused a datagram libprotobuf takes: ") + to_string(ours.error) +
           " (field '" + ours.field + "')";
  }
  if (poses_finite(pb)) return "the codec said non-finite, libprotobuf decoded finite values";
  return "";
}

}  // namespace contourd::protocol::egm::oracle
