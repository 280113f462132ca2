// Fuzz target for the protocol v1.1 decoders (decode_status, decode_path and decode_command).
// Every input is fed to all three. Properties (a violation traps, which libFuzzer reports as a
// crash):
// - a decoded frame re-encodes to exactly the input bytes;
// - the outcome (frame or which DecodeError) equals an independent classification written from
//   rapid/PROTOCOL.md: size, then magic, then undefined flag bits, then any float whose exponent
//   field is all ones (NaN or infinity). The round trip alone would not notice a decoder that
//   accepts a NaN or an undefined flag, since those bytes re-encode unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <span>

#include "contourd/protocol/frames.hpp"
#include "fuzz_target.hpp"

namespace {

using contourd::protocol::DecodeError;
using contourd::protocol::Frame;
using contourd::protocol::frame_size;

struct Layout {
  const char* magic;            // the four magic bytes in wire order
  std::size_t first_float;      // offset of the first f32 field
  std::size_t float_count;      // consecutive f32 fields from first_float
  std::size_t flags;            // offset of the u32 flags field
  std::uint32_t defined_flags;  // the flag bits protocol v1.1 defines
};

constexpr Layout status_layout{"CTS1", 8, 6, 32, 0x7u};
constexpr Layout command_layout{"CTC1", 8, 7, 36, 0x3u};
constexpr Layout path_layout{"CTP1", 8, 6, 32, 0x0u};

std::uint32_t u32_le(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

/// The outcome protocol v1.1 prescribes: nullopt for an accepted frame, else the first failure.
std::optional<DecodeError> expected_outcome(const std::uint8_t* data, std::size_t size,
                                            const Layout& layout) {
  if (size != frame_size) return DecodeError::wrong_size;
  if (std::memcmp(data, layout.magic, 4) != 0) return DecodeError::wrong_magic;
  if ((u32_le(data + layout.flags) & ~layout.defined_flags) != 0) {
    return DecodeError::unknown_flags;
  }
  for (std::size_t i = 0; i < layout.float_count; ++i) {
    const std::uint32_t bits = u32_le(data + layout.first_float + 4 * i);
    if ((bits & 0x7F800000u) == 0x7F800000u) return DecodeError::non_finite;
  }
  return std::nullopt;
}

bool same_bytes(const Frame& encoded, const std::uint8_t* data, std::size_t size) {
  return size == encoded.size() && std::memcmp(encoded.data(), data, size) == 0;
}

const char* name_of(std::optional<DecodeError> outcome) {
  return outcome ? contourd::protocol::to_string(*outcome) : "accepted";
}

/// Traps unless `decoded` (a StatusDecode, PathDecode or CommandDecode) agrees with the input
/// bytes.
template <class Decode>
void check(const Decode& decoded, const std::uint8_t* data, std::size_t size, const Layout& layout,
           const char* decoder) {
  const std::optional<DecodeError> expected = expected_outcome(data, size, layout);
  const std::optional<DecodeError> actual =
      decoded.frame ? std::nullopt : std::optional<DecodeError>(decoded.error);
  if (actual != expected) {
    std::fprintf(stderr, "%s: expected %s, got %s\n", decoder, name_of(expected), name_of(actual));
    contourd::fuzz::property_violated("decoder outcome differs from protocol v1.1");
  }
  if (decoded.frame && !same_bytes(contourd::protocol::encode(*decoded.frame), data, size)) {
    contourd::fuzz::property_violated("decoded frame does not re-encode to the input bytes",
                                      decoder);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> input(reinterpret_cast<const std::byte*>(data), size);
  check(contourd::protocol::decode_status(input), data, size, status_layout, "decode_status");
  check(contourd::protocol::decode_path(input), data, size, path_layout, "decode_path");
  check(contourd::protocol::decode_command(input), data, size, command_layout, "decode_command");
  return 0;
}
