#pragma once
// ABB Externally Guided Motion over UDP (src/protocol/egm.proto: ABB's "sensor interface V1.1",
// proto2, package abb.egm): the subset contourd reads from an EgmRobot and writes into an
// EgmSensor, encoded and decoded by hand on fixed-size types, so the cycle thread neither
// allocates nor links libprotobuf. The rules are protobuf's: unknown fields skipped (groups
// included), a sub-message that occurs twice merged, the last value of a scalar kept, proto2's
// closed enums (an unknown value leaves the field unset), required fields checked on the merged
// message, a nesting limit of 100. contourd adds one: the pose values must be finite.
// libprotobuf is the oracle in tests/protocol/egm_codec_test.cpp and tests/fuzz.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace contourd::protocol::egm {

inline constexpr std::uint16_t default_port = 6510;  // RobotWare's default UdpUc remote port
/// The largest EgmSensor encode_sensor writes (header with 32-bit seqno and tm, pose).
inline constexpr std::size_t sensor_message_max_size = 87;

enum class MessageType : std::uint32_t {
  undefined = 0,
  command = 1,
  data = 2,        // from the robot controller
  correction = 3,  // from the sensor (position guidance)
  path_correction = 4
};
enum class MotorState : std::uint32_t { undefined = 0, on = 1, off = 2 };
enum class MciState : std::uint32_t { undefined = 0, error = 1, stopped = 2, running = 3 };
enum class RapidExecState : std::uint32_t { undefined = 0, stopped = 1, running = 2 };

struct Cartesian {  // mm
  double x = 0, y = 0, z = 0;
};
struct Quaternion {  // u0 the scalar part, as RAPID's orient q1
  double u0 = 1, u1 = 0, u2 = 0, u3 = 0;
};
struct Euler {  // degrees
  double x = 0, y = 0, z = 0;
};
struct Pose {
  std::optional<Cartesian> pos;
  std::optional<Quaternion> orient;
  std::optional<Euler> euler;
};
struct Clock {  // since 1970-01-01
  std::uint64_t sec = 0, usec = 0;
};
struct Header {
  std::optional<std::uint32_t> seqno;
  std::optional<std::uint32_t> tm_ms;
  std::optional<MessageType> mtype;
};

/// What contourd reads from an EgmRobot. Each member is set when the message carried it:
/// feedback = feedBack.cartesian, feedback_time = feedBack.time, planned = planned.cartesian.
struct RobotMessage {
  std::optional<Header> header;
  std::optional<Pose> feedback;
  std::optional<Clock> feedback_time;
  std::optional<Pose> planned;
  std::optional<MotorState> motor_state;
  std::optional<MciState> mci_state;
  std::optional<bool> mci_convergence_met;
  std::optional<RapidExecState> rapid_exec_state;
};

/// What contourd writes: header (seqno, tm, mtype CORRECTION) and planned.cartesian (pos and
/// orient as a quaternion).
struct SensorMessage {
  std::uint32_t seqno = 0;
  std::uint32_t tm_ms = 0;
  Cartesian pos;
  Quaternion orient;
};

enum class DecodeError : std::uint8_t {
  none,
  truncated,         // a field runs past the end of the datagram
  malformed,         // bad varint, field number 0, wire type 6 or 7, stray end of group
  too_deep,          // nesting beyond 100 (messages and groups)
  missing_required,  // a present sub-message lacks a required field (proto2)
  non_finite,        // a pose value is NaN or infinite
};

const char* to_string(DecodeError e);

struct RobotDecode {
  std::optional<RobotMessage> message;
  DecodeError error = DecodeError::none;
  /// Static text naming the field the error is about ("feedBack.cartesian.pos.z"), or "".
  const char* field = "";
};

RobotDecode decode_robot(std::span<const std::byte> bytes);

/// Writes the EgmSensor into `out`; returns the number of bytes, 0 if `out` is too small
/// (sensor_message_max_size always suffices).
std::size_t encode_sensor(const SensorMessage& m, std::span<std::byte> out);

}  // namespace contourd::protocol::egm
