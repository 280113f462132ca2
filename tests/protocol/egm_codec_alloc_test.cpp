// The EGM codec runs on the cycle thread: decoding an EgmRobot and encoding an EgmSensor must not
// touch the heap. Its own executable (allocation_counter.hpp replaces malloc and friends); the
// datagrams are written by libprotobuf before counting starts.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include <array>
#include <string>

#include "contourd/protocol/egm.hpp"
#include "egm.pb.h"

namespace contourd::protocol::egm {
namespace {

using fakes::heap::allocations;
using fakes::heap::counting;
using fakes::heap::frees;

std::string full_robot_message() {
  abb::egm::EgmRobot m;
  m.mutable_header()->set_seqno(41);
  m.mutable_header()->set_tm(123456);
  m.mutable_header()->set_mtype(abb::egm::EgmHeader::MSGTYPE_DATA);
  for (auto* pose :
       {m.mutable_feedback()->mutable_cartesian(), m.mutable_planned()->mutable_cartesian()}) {
    pose->mutable_pos()->set_x(812.5);
    pose->mutable_pos()->set_y(-20);
    pose->mutable_pos()->set_z(1000);
    pose->mutable_orient()->set_u0(0);
    pose->mutable_orient()->set_u1(0);
    pose->mutable_orient()->set_u2(1);
    pose->mutable_orient()->set_u3(0);
    pose->mutable_euler()->set_x(180);
    pose->mutable_euler()->set_y(0);
    pose->mutable_euler()->set_z(0);
  }
  for (int j = 0; j < 6; ++j) m.mutable_feedback()->mutable_joints()->add_joints(j * 10.0);
  m.mutable_feedback()->mutable_time()->set_sec(1700000000);
  m.mutable_feedback()->mutable_time()->set_usec(4000);
  m.mutable_motorstate()->set_state(abb::egm::EgmMotorState::MOTORS_ON);
  m.mutable_mcistate()->set_state(abb::egm::EgmMCIState::MCI_RUNNING);
  m.set_mciconvergencemet(true);
  m.mutable_rapidexecstate()->set_state(abb::egm::EgmRapidCtrlExecState::RAPID_RUNNING);
  for (int j = 0; j < 6; ++j) m.mutable_measuredforce()->add_force(0.5 * j);
  return m.SerializeAsString();
}

TEST(EgmCodecAlloc, CountingWorks) {
  counting = true;
  allocations = 0;
  ::operator delete(::operator new(16));
  counting = false;
  EXPECT_EQ(allocations, 1u);
}

TEST(EgmCodecAlloc, NoHeapCallInAThousandDecodesAndEncodes) {
  const std::string wire = full_robot_message();
  const std::span<const std::byte> datagram(reinterpret_cast<const std::byte*>(wire.data()),
                                            wire.size());
  const std::string damaged = wire.substr(0, wire.size() / 2);  // refused: also no heap
  const std::span<const std::byte> half(reinterpret_cast<const std::byte*>(damaged.data()),
                                        damaged.size());
  std::array<std::byte, sensor_message_max_size> out{};
  std::size_t decoded = 0, refused = 0, encoded_bytes = 0;
  counting = true;
  allocations = 0;
  frees = 0;
  for (std::uint32_t i = 0; i < 1000; ++i) {
    const RobotDecode d = decode_robot(datagram);
    if (d.message && d.message->planned) ++decoded;
    if (!decode_robot(half).message) ++refused;
    SensorMessage s;
    s.seqno = i;
    s.tm_ms = 4 * i;
    s.pos = d.message->planned->pos.value_or(Cartesian{});
    encoded_bytes += encode_sensor(s, out);
  }
  counting = false;
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(frees, 0u);
  EXPECT_EQ(decoded, 1000u);
  EXPECT_EQ(refused, 1000u);
  EXPECT_GT(encoded_bytes, 70'000u);
}

}  // namespace
}  // namespace contourd::protocol::egm
