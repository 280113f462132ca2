#pragma once
// What the RAPID program's world routines share (private to the cell's controller): the cell's
// motion and robot socket, where sent frames go, the virtual controller's I/O configuration and
// what the program did to it. rapid_sockets.cpp, rapid_motion.cpp and rapid_io.cpp register the
// routines; rapid_controller.cpp owns this and runs the engine.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "contourd/cell/rapid/engine.hpp"
#include "contourd/cell/sim/egm_controller.hpp"
#include "contourd/cell/sim/motion_model.hpp"
#include "robot_server.hpp"

namespace contourd::cell {

/// What the program is blocked on, so that the cell's clock can feed it (clocks.cpp).
enum class ProgramWait : std::uint8_t { other, accept, receive };

/// A digital output changing level (SetDO, PulseDO), in controller time.
struct OutputEvent {
  double t_s = 0.0;
  std::string signal;
  bool high = false;
};

/// Where the program's SocketSend goes: the cell (which sends a status frame when the daemon reads
/// the sensors for it) and where the program's SocketClose of the client goes.
class ProgramOutput {
 public:
  virtual ~ProgramOutput() = default;
  virtual void transmit(std::span<const std::byte> bytes) = 0;
  /// The program closed the client socket: the cell closes it once the frames before are out.
  virtual void close_client() = 0;
};

struct RapidWorld {
  RapidWorld(MotionModel& m, ProgramOutput& out, std::function<double()> clock, double dt_s)
      : motion(m), output(out), now_s(std::move(clock)), egm(m, dt_s) {}

  MotionModel& motion;
  RobotServer* server = nullptr;  ///< attached before the program starts
  ProgramOutput& output;
  std::function<double()> now_s;  ///< controller time
  rapid::Engine* engine = nullptr;
  int lookahead_moves = 3;  ///< fly-by MoveL returns once no more moves are unfinished
  std::string pc_address;   ///< the address a client on 127.0.0.1 has for the program
  std::vector<std::string> digital_outputs;  ///< the I/O configuration's digital outputs
  std::vector<std::string> udpuc_devices;    ///< the I/O configuration's UdpUc devices (EGM)

  // ---- Externally Guided Motion (rapid_egm.cpp) ----
  EgmController egm;

  // ---- sockets (rapid_sockets.cpp) ----
  enum class SocketState : std::uint8_t { created, bound, listening, connected };
  struct Socket {
    SocketState state = SocketState::created;
    bool is_client = false;  ///< accepted by SocketAccept: the cell's one client connection
  };
  std::map<int, Socket> sockets;
  int next_socket_id = 1;
  std::uint64_t accepted_connections = 0;  ///< the server's connections() at the last accept
  ProgramWait waiting = ProgramWait::other;
  std::size_t waiting_bytes = 0;  ///< what a pending SocketReceive waits for

  // ---- digital outputs (rapid_io.cpp) ----
  std::map<std::string, bool> output_level;
  std::vector<OutputEvent> output_events;
  struct Pulse {
    std::string signal;
    double end_s = 0.0;
  };
  std::vector<Pulse> pulses;  ///< running PulseDO pulses
  /// Ends the pulses that are over at `t_s` (called every step).
  void end_pulses(double t_s);
  void set_output(const std::string& signal, bool high, double t_s);
};

/// A num or dnum argument as a double.
double number(const rapid::Value& v);
/// A pose (or robtarget) record as the cell's Pose.
Pose pose_of(const rapid::Value& record);
bool is_identity(const Pose& p);
/// The TCP z of `tool` (tooldata); raises ERR_ARGVALERR for a TCP off the flange's z axis.
double tcp_z_of(const rapid::Value& tool, rapid::CallContext& ctx);
/// Raises ERR_ARGVALERR when \WObj is present and not wobj0.
void require_wobj0(rapid::Arguments& args, rapid::CallContext& ctx);

void add_socket_routines(rapid::Engine& engine, RapidWorld& world);
void add_motion_routines(rapid::Engine& engine, RapidWorld& world);
void add_io_routines(rapid::Engine& engine, RapidWorld& world);
void add_egm_routines(rapid::Engine& engine, RapidWorld& world);

}  // namespace contourd::cell
