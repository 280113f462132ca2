#pragma once
// The virtual cell's robot controller: it executes a RAPID module (rapid/ContourServer.mod unless
// told otherwise) in the RAPID engine (include/contourd/cell/rapid/engine.hpp), as an IRC5 runs it
// in its motion task, and is the program's world: the robot socket (rapid_sockets.cpp), the motion
// (rapid_motion.cpp), the digital outputs (rapid_io.cpp), the event log and the controller clock
// (the cell's time). The cell calls step() once per simulation step; the program runs whenever what
// it waits for has happened.
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "contourd/cell/rapid/engine.hpp"
#include "contourd/util/result.hpp"
#include "rapid_world.hpp"

namespace contourd::cell {

struct ControllerSetup {
  std::string module_path;  ///< the RAPID module to load
  /// How a client on 127.0.0.1 appears to the program (SocketAccept \ClientAddress): the
  /// module's CLIENT_ADDRESS, so that the unchanged module accepts the daemon.
  std::string pc_address = "192.168.125.2";
  /// The virtual controller's I/O configuration: its digital outputs (AliasIO finds these).
  std::vector<std::string> digital_outputs{"doContourSync"};
  /// Its UdpUc devices (EGMSetupUC finds these): the PC's, as rapid/README.md configures it.
  std::vector<std::string> udpuc_devices{"ContourPC"};
  double dt_s = 0.001;      ///< the cell's step (EGM's filter)
  int lookahead_moves = 3;  ///< a fly-by MoveL returns while at most this many moves are unfinished
  std::FILE* log = stderr;  ///< the event log, one line each; nullptr: kept in memory only
};

class RapidController final : public rapid::Host {
 public:
  /// The module loaded and checked, or every problem as "file:line:column: message" lines (the
  /// caller exits 2: bad input).
  static util::Result<std::unique_ptr<RapidController>> load(const ControllerSetup& setup,
                                                             MotionModel& motion,
                                                             ProgramOutput& output,
                                                             std::function<double()> now_s);
  ~RapidController() override;

  /// The robot server the program's sockets use; before start().
  void attach(RobotServer& server) { world_.server = &server; }
  /// Runs main until it first waits.
  void start();
  /// One step of the controller at the cell's time: pulses end; the program runs as long as what
  /// it waits for has happened.
  void step();

  ProgramWait waiting_for() const { return world_.waiting; }
  /// A pending SocketReceive's byte count.
  std::size_t receive_bytes() const { return world_.waiting_bytes; }
  bool stopped() const;
  /// Why the program stopped (an unhandled error, with the controller-style event message).
  const std::string& stop_message() const;

  const std::vector<OutputEvent>& output_events() const { return world_.output_events; }
  const std::vector<std::string>& event_log() const { return event_log_; }
  const rapid::Engine& engine() const { return *engine_; }
  /// The controller's Externally Guided Motion (the cell streams and steps it).
  EgmController& egm() { return world_.egm; }
  const EgmController& egm() const { return world_.egm; }

  // rapid::Host
  double now_s() override { return world_.now_s(); }
  void log(std::string_view line) override;

 private:
  RapidController(const ControllerSetup& setup, MotionModel& motion, ProgramOutput& output,
                  std::function<double()> now_s);

  ControllerSetup setup_;
  std::unique_ptr<rapid::Engine> engine_;
  RapidWorld world_;
  std::vector<std::string> event_log_;
};

/// The whole file at `path`, or nullopt.
std::optional<std::string> read_module(const std::string& path);

}  // namespace contourd::cell
