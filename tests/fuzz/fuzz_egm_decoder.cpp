// Fuzz target for the EGM codec's decoder (protocol::egm::decode_robot), with libprotobuf (the
// code generated from src/protocol/egm.proto) as the oracle. Properties (a violation traps):
// - the codec never takes a datagram libprotobuf refuses;
// - when both take it, every field the codec reads equals libprotobuf's;
// - the codec refuses what libprotobuf takes only for a pose value that is not finite;
// - libprotobuf's own serialization of what it decoded (the canonical bytes a controller sends)
//   is judged the same way.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "egm_oracle.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> input(reinterpret_cast<const std::byte*>(data), size);
  if (const std::string wrong = contourd::protocol::egm::oracle::judge(input); !wrong.empty()) {
    contourd::fuzz::property_violated(wrong.c_str());
  }
  abb::egm::EgmRobot pb;
  if (pb.ParsePartialFromArray(data, static_cast<int>(size)) && pb.IsInitialized()) {
    const std::string canonical = pb.SerializeAsString();
    const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(canonical.data()),
                                           canonical.size());
    if (const std::string wrong = contourd::protocol::egm::oracle::judge(bytes); !wrong.empty()) {
      contourd::fuzz::property_violated("on libprotobuf's re-serialization", wrong);
    }
  }
  return 0;
}
