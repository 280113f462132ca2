// rapid/ContourServer.mod against include/contourd/protocol/frames.hpp, on the RAPID engine's
// load and parse of the module (module_source.hpp says which copy). The real pair agrees;
// changing either side alone (the module text, or the expectations that come from frames.hpp)
// makes the check report it.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "contourd/protocol/frames.hpp"
#include "rapid_consistency.hpp"

#include "module_source.hpp"

namespace contourd::rapid_check {
namespace {

std::string all(const std::vector<std::string>& problems) {
  std::string s;
  for (const std::string& p : problems) s += p + "\n";
  return s;
}

std::string replace_once(const std::string& src, const std::string& from, const std::string& to) {
  const std::size_t at = src.find(from);
  if (at == std::string::npos) throw std::runtime_error("not in module: " + from);
  if (src.find(from, at + 1) != std::string::npos) throw std::runtime_error("ambiguous: " + from);
  std::string out = src;
  out.replace(at, from.size(), to);
  return out;
}

// Exactly the problems expected: each listed fragment appears in some problem, and there are
// `count` problems.
void expect_problems(const std::vector<std::string>& problems, std::size_t count,
                     std::initializer_list<std::string> fragments) {
  EXPECT_EQ(problems.size(), count) << all(problems);
  for (const std::string& f : fragments) {
    EXPECT_TRUE(std::any_of(problems.begin(), problems.end(),
                            [&](const std::string& p) { return p.find(f) != std::string::npos; }))
        << "no problem mentions '" << f << "':\n"
        << all(problems);
  }
}

TEST(RapidConsistency, ModuleAgreesWithFramesHpp) {
  const std::vector<std::string> problems =
      check_consistency(module_source(), expectations_from_frames_hpp());
  EXPECT_TRUE(problems.empty()) << all(problems);
}

TEST(RapidConsistency, ExpectationsTileEveryFrameWithFourByteFields) {
  // The expectation table itself covers every byte of each 40-byte frame (command, status, path:
  // one rawbytes buffer each) exactly once (the float bit-pattern reads share their offsets with
  // the \Float4 reads).
  const ProtocolExpectations e = expectations_from_frames_hpp();
  for (const char* buffer : {"cmd_raw", "status_raw", "path_raw"}) {
    std::vector<int> covered(protocol::frame_size, 0);
    for (const auto* accesses : {&e.unpacks, &e.packs}) {
      for (const FieldAccess& a : *accesses) {
        if (a.buffer != buffer || a.value.rfind("float_bits", 0) == 0) continue;
        for (std::size_t b = a.offset; b < a.offset + 4; ++b) ++covered.at(b);
      }
    }
    for (std::size_t b = 0; b < protocol::frame_size; ++b) {
      EXPECT_EQ(covered[b], 1) << buffer << " byte " << b;
    }
  }
}

// ---- One side changed: the RAPID module ---------------------------------------------------

TEST(RapidConsistencyMutations, OffsetConstantChangedInTheModule) {
  const std::string text =
      replace_once(module_source(), "CONST num CMD_OFS_DZ := 20;", "CONST num CMD_OFS_DZ := 24;");
  // Both reads of dz (bit pattern and \Float4) now use byte 24.
  expect_problems(check_consistency(text, expectations_from_frames_hpp()), 2,
                  {"command dz bits: start index 25 is byte offset 24, frames.hpp says 20",
                   "command dz: start index 25 is byte offset 24, frames.hpp says 20"});
}

TEST(RapidConsistencyMutations, OneBasedIndexForgottenInOneCall) {
  const std::string text = replace_once(module_source(), "STS_OFS_CLOCK + 1 \\IntX:=UDINT",
                                        "STS_OFS_CLOCK \\IntX:=UDINT");
  expect_problems(check_consistency(text, expectations_from_frames_hpp()), 1,
                  {"status clock: start index 36 is byte offset 35, frames.hpp says 36"});
}

TEST(RapidConsistencyMutations, TwoFieldsSwapped) {
  std::string text = replace_once(module_source(), "CMD_OFS_DTHETA_X + 1, cmd_dtheta_x \\Float4",
                                  "CMD_OFS_DTHETA_X + 1, cmd_dtheta_y_tmp \\Float4");
  text = replace_once(text, "CMD_OFS_DTHETA_Y + 1, cmd_dtheta_y \\Float4",
                      "CMD_OFS_DTHETA_Y + 1, cmd_dtheta_x \\Float4");
  text = replace_once(text, "cmd_dtheta_y_tmp", "cmd_dtheta_y");
  expect_problems(check_consistency(text, expectations_from_frames_hpp()), 2,
                  {"command dtheta_x: start index 29 is byte offset 28, frames.hpp says 24",
                   "command dtheta_y: start index 25 is byte offset 24, frames.hpp says 28"});
}

TEST(RapidConsistencyMutations, WrongFormat) {
  const std::string text = replace_once(module_source(), "CMD_OFS_DZ + 1, cmd_dz \\Float4",
                                        "CMD_OFS_DZ + 1, cmd_dz \\IntX:=DINT");
  expect_problems(check_consistency(text, expectations_from_frames_hpp()), 1,
                  {"line ", "command dz: expected \\Float4"});
  const std::string intx = replace_once(module_source(), "STS_OFS_SEQ + 1 \\IntX:=UDINT",
                                        "STS_OFS_SEQ + 1 \\IntX:=DINT");
  expect_problems(check_consistency(intx, expectations_from_frames_hpp()), 1,
                  {"status seq: expected \\IntX:=UDINT"});
}

TEST(RapidConsistencyMutations, BigEndianSwitch) {
  // \\Network goes between RawData and StartIndex (RAPID's argument order).
  const std::string text = replace_once(module_source(), "cmd_raw, CMD_OFS_SEQ + 1, cmd_seq",
                                        "cmd_raw \\Network, CMD_OFS_SEQ + 1, cmd_seq");
  expect_problems(check_consistency(text, expectations_from_frames_hpp()), 1,
                  {"command seq: \\Network makes it big-endian"});
}

TEST(RapidConsistencyMutations, MagicChangedInTheModule) {
  const std::string text = replace_once(module_source(), "CONST dnum STATUS_MAGIC := 827544643;",
                                        "CONST dnum STATUS_MAGIC := 827544644;");
  expect_problems(check_consistency(text, expectations_from_frames_hpp()), 1,
                  {"CONST STATUS_MAGIC is 827544644, frames.hpp says 827544643"});
}

TEST(RapidConsistencyMutations, FrameSizePortAndFlagsChangedInTheModule) {
  std::string text =
      replace_once(module_source(), "CONST num FRAME_SIZE := 40;", "CONST num FRAME_SIZE := 44;");
  // The constant, the \ReadNoOfBytes and the RawBytesLen check all depend on it.
  expect_problems(check_consistency(text, expectations_from_frames_hpp()), 3,
                  {"CONST FRAME_SIZE is 44", "\\ReadNoOfBytes:=40", "RawBytesLen(cmd_raw) <> 40"});
  text = replace_once(module_source(), "CONST num SERVER_PORT := 11020;",
                      "CONST num SERVER_PORT := 11021;");
  expect_problems(check_consistency(text, expectations_from_frames_hpp()), 1,
                  {"CONST SERVER_PORT is 11021, frames.hpp says 11020"});
  text = replace_once(module_source(), "CONST dnum STATUS_REJECTED := 4;",
                      "CONST dnum STATUS_REJECTED := 8;");
  expect_problems(check_consistency(text, expectations_from_frames_hpp()), 1,
                  {"CONST STATUS_REJECTED is 8, frames.hpp says 4"});
}

TEST(RapidConsistencyMutations, FieldNoLongerPacked) {
  const std::string text = replace_once(
      module_source(), "    PackRawBytes status_ey, status_raw, STS_OFS_EY + 1 \\Float4;\n", "");
  expect_problems(check_consistency(text, expectations_from_frames_hpp()), 1,
                  {"status ey: 0 PackRawBytes calls"});
}

TEST(RapidConsistencyMutations, FieldPackedTwiceAndAnotherMissing) {
  const std::string text = replace_once(module_source(), "PackRawBytes status_ex, status_raw",
                                        "PackRawBytes status_ez, status_raw");
  expect_problems(check_consistency(text, expectations_from_frames_hpp()), 3,
                  {"status ez: start index 29 is byte offset 28, frames.hpp says 20",
                   "status ez: 2 PackRawBytes calls", "status ex: 0 PackRawBytes calls"});
}

TEST(RapidConsistencyMutations, StartIndexThatCannotBeEvaluated) {
  // A VAR in the start index: the engine loads it, but its value is not known before run time.
  const std::string text = replace_once(module_source(), "CMD_OFS_FLAGS + 1, cmd_flags",
                                        "CMD_OFS_FLAGS + tool_dz, cmd_flags");
  expect_problems(check_consistency(text, expectations_from_frames_hpp()), 1,
                  {"command flags: cannot evaluate the start index 'cmd_ofs_flags+tool_dz'"});
}

TEST(RapidConsistencyMutations, StartIndexComputedFromConstantsIsEvaluated) {
  const std::string text = replace_once(module_source(), "CMD_OFS_FLAGS + 1, cmd_flags",
                                        "CMD_OFS_FLAGS * 1 + 1, cmd_flags");
  expect_problems(check_consistency(text, expectations_from_frames_hpp()), 0, {});
}

TEST(RapidConsistencyMutations, ReceiveWithoutTheWatchdogTime) {
  const std::string forever =
      replace_once(module_source(), "\\Time:=WATCHDOG_S", "\\Time:=WAIT_MAX");
  expect_problems(check_consistency(forever, expectations_from_frames_hpp()), 1,
                  {"SocketReceive with \\Time:=WAIT_MAX never times out"});
  const std::string default_time = replace_once(module_source(), " \\Time:=WATCHDOG_S", "");
  expect_problems(check_consistency(default_time, expectations_from_frames_hpp()), 1,
                  {"SocketReceive without \\Time waits 60 s"});
}

TEST(RapidConsistencyMutations, ModuleTheEngineRejectsIsReportedFirst) {
  const std::string text =
      replace_once(module_source(), "L_MID_MM + cmd_dz;", "L_MID_MM + cmd_dzz;");
  const std::vector<std::string> problems = check_consistency(text, expectations_from_frames_hpp());
  ASSERT_EQ(problems.size(), 1u) << all(problems);
  EXPECT_NE(problems[0].find("ContourServer.mod:"), std::string::npos) << problems[0];
  EXPECT_NE(problems[0].find("undeclared name 'cmd_dzz'"), std::string::npos) << problems[0];
}

// ---- One side changed: the C++ protocol (expectations built from frames.hpp) ----------------

TEST(RapidConsistencyMutations, OffsetChangedInFramesHpp) {
  ProtocolExpectations e = expectations_from_frames_hpp();
  for (FieldAccess& a : e.packs) {
    if (a.field == "status flags") a.offset = 36;
    if (a.field == "status clock") a.offset = 32;
  }
  expect_problems(check_consistency(module_source(), e), 2,
                  {"status flags: start index 33 is byte offset 32, frames.hpp says 36",
                   "status clock: start index 37 is byte offset 36, frames.hpp says 32"});
}

TEST(RapidConsistencyMutations, MagicPortAndFlagChangedInFramesHpp) {
  ProtocolExpectations e = expectations_from_frames_hpp();
  for (NamedConstant& c : e.constants) {
    if (c.rapid_name == "COMMAND_MAGIC") c.value = 0x32435443;  // "CTC2"
    if (c.rapid_name == "SERVER_PORT") c.value = 11030;
    if (c.rapid_name == "FLAG_STOP") c.value = 4;
  }
  expect_problems(check_consistency(module_source(), e), 3,
                  {"CONST COMMAND_MAGIC is 826496067, frames.hpp says 843273283",
                   "CONST SERVER_PORT is 11020, frames.hpp says 11030",
                   "CONST FLAG_STOP is 2, frames.hpp says 4"});
}

TEST(RapidConsistencyMutations, FrameSizeChangedInFramesHpp) {
  ProtocolExpectations e = expectations_from_frames_hpp();
  e.frame_size = 48;
  for (NamedConstant& c : e.constants) {
    if (c.rapid_name == "FRAME_SIZE") c.value = 48;
  }
  expect_problems(check_consistency(module_source(), e), 3,
                  {"CONST FRAME_SIZE is 40, frames.hpp says 48", "\\ReadNoOfBytes:=48",
                   "RawBytesLen(cmd_raw) <> 48"});
}

TEST(RapidConsistencyMutations, FieldAddedInFramesHpp) {
  ProtocolExpectations e = expectations_from_frames_hpp();
  e.packs.push_back({"status load", "status_raw", "status_load", 40, WireFormat::float4});
  expect_problems(check_consistency(module_source(), e), 1, {"status load: 0 PackRawBytes calls"});
}

}  // namespace
}  // namespace contourd::rapid_check
