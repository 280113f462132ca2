#pragma once
// contour-cell's command line.
#include <cstdint>
#include <optional>
#include <string>

#include "clocks.hpp"
#include "contourd/util/result.hpp"
#include "scenario.hpp"

namespace contourd::cell {

struct Options {
  std::string scenario;
  std::string sysfs_dir;
  std::uint16_t port = 0;
  std::optional<std::uint16_t> egm_port;  ///< the PC's EGM port (an EGM preset needs it)
  std::string truth;
  std::string result;  ///< --result: the run's end and dense truth as JSON ("" = not written)
  ClockKind clock = ClockKind::lockstep;
  std::optional<PresetName> preset;  ///< overrides the scenario's
  std::string preset_dir;            ///< where <preset>.yaml and tool.yaml live
  std::string robot_program;         ///< the RAPID module; "" = the scenario's, else the shipped
  std::string pc_address = "192.168.125.2";  ///< how a client on 127.0.0.1 looks to the program
  double accept_timeout_s = 30.0;
  bool quiet = false;
  bool help = false;
  bool print_calibration = false;
  bool describe_scenario = false;  ///< print the scenario as JSON (for tools/run-scenario)
};

/// The options, or one message saying what is wrong.
util::Result<Options> parse_options(int argc, const char* const* argv,
                                    const std::string& default_preset_dir);

/// The --help text.
std::string usage();

}  // namespace contourd::cell
