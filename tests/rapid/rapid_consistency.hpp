#pragma once
// Consistency of rapid/ContourServer.mod with the C++ protocol (frames.hpp): the constants the
// module declares (their values as the RAPID engine loads them) and the byte offsets and formats
// its UnpackRawBytes / PackRawBytes calls really use (from the engine's parse of the module; a
// start index is evaluated from literals and CONSTs). The expectations are built from frames.hpp
// in one place (expectations_from_frames_hpp), so a change on either side alone shows up as a
// problem. The module must load in the engine first: its diagnostics are problems too.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace contourd::rapid_check {

enum class WireFormat { udint, float4 };  ///< \IntX:=UDINT (u32) or \Float4 (f32), little-endian

/// One field access: `value` unpacked from / packed into `buffer` at byte `offset` (0-based).
struct FieldAccess {
  std::string field;   ///< protocol field, for messages ("command ddx")
  std::string buffer;  ///< RAPID rawbytes variable
  std::string value;   ///< RAPID value expression as written without spaces (case-insensitive)
  std::size_t offset;
  WireFormat format;
};

/// A CONST the module must declare with exactly this numeric value.
struct NamedConstant {
  std::string rapid_name;
  double value;
};

struct ProtocolExpectations {
  std::vector<NamedConstant> constants;
  std::vector<FieldAccess> unpacks;  ///< UnpackRawBytes calls (command frame)
  std::vector<FieldAccess> packs;    ///< PackRawBytes calls (status frame)
  std::string receive_buffer;        ///< SocketReceive \RawData:=..., \ReadNoOfBytes:=frame size
  std::size_t frame_size = 0;
};

ProtocolExpectations expectations_from_frames_hpp();

/// Every disagreement as one readable line; empty when the module agrees.
std::vector<std::string> check_consistency(std::string_view module_source,
                                           const ProtocolExpectations& expected);

/// `s` in lower case: RAPID names are case-insensitive.
std::string lower(std::string s);

}  // namespace contourd::rapid_check
