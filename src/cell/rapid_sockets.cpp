// The RAPID program's socket messaging (option 616-1 PC Interface) on the cell's robot server: a
// real TCP server on 127.0.0.1, one client at a time. SocketBind binds whatever the module says to
// the cell's --port on 127.0.0.1 (the port is the run's, not SERVER_PORT); SocketAccept's
// \ClientAddress shows a client from 127.0.0.1 as the PC address the module expects
// (--pc-address, its CLIENT_ADDRESS by default) and any other loopback client as itself, so the
// module's whitelist is tested by connecting from 127.0.0.2. \Data (byte arrays) and UDP are not
// modelled: they raise ERR_ARGVALERR.
#include <cmath>
#include <limits>
#include <string>

#include "rapid_routines.hpp"

namespace contourd::cell {
namespace {

/// RAPID's default \Time of SocketAccept and SocketReceive, s.
constexpr double default_socket_time_s = 60.0;
/// The predefined WAIT_MAX: wait without a time limit.
constexpr double wait_max_s = 8388608.0;

RapidWorld::Socket& socket_of(RapidWorld& w, Arguments& args, const char* name, CallContext& ctx) {
  const int id = args.ref(name).as_handle().id;
  const auto it = w.sockets.find(id);
  if (it == w.sockets.end()) {
    ctx.raise(ErrorCode::ERR_SOCK_STATE, std::string(name) + " is not a created socket");
  }
  return it->second;
}

double deadline_of(Arguments& args, CallContext& ctx) {
  const double t = args.present("Time") ? number(args.get("Time")) : default_socket_time_s;
  if (t >= wait_max_s) return std::numeric_limits<double>::infinity();
  return ctx.host().now_s() + t;
}

void socket_create(RapidWorld& w, Arguments& args, CallContext& ctx) {
  if (args.present("UDP")) ctx.raise(ErrorCode::ERR_ARGVALERR, "UDP sockets: not in the cell");
  int& id = args.ref("Socket").as_handle().id;
  if (w.sockets.count(id) != 0) ctx.raise(ErrorCode::ERR_SOCK_STATE, "the socket exists already");
  id = w.next_socket_id++;
  w.sockets[id] = RapidWorld::Socket{};
}

void socket_bind(RapidWorld& w, Arguments& args, CallContext& ctx) {
  RapidWorld::Socket& s = socket_of(w, args, "Socket", ctx);
  if (s.state != RapidWorld::SocketState::created) {
    ctx.raise(ErrorCode::ERR_SOCK_STATE, "SocketBind: the socket is not newly created");
  }
  // The cell's robot server listens on 127.0.0.1 at the run's port whatever the module binds.
  s.state = RapidWorld::SocketState::bound;
}

void socket_listen(RapidWorld& w, Arguments& args, CallContext& ctx) {
  RapidWorld::Socket& s = socket_of(w, args, "Socket", ctx);
  if (s.state != RapidWorld::SocketState::bound) {
    ctx.raise(ErrorCode::ERR_SOCK_STATE, "SocketListen: the socket is not bound");
  }
  s.state = RapidWorld::SocketState::listening;
}

void socket_accept(RapidWorld& w, Arguments& args, CallContext& ctx) {
  if (socket_of(w, args, "Socket", ctx).state != RapidWorld::SocketState::listening) {
    ctx.raise(ErrorCode::ERR_SOCK_STATE, "SocketAccept: the socket is not listening");
  }
  const double deadline = deadline_of(args, ctx);
  w.waiting = ProgramWait::accept;
  // A connection the program has not taken yet (the one it closed may linger until the frames
  // before the close are out).
  const auto fresh = [&w] {
    return w.server->connected() && w.server->connections() != w.accepted_connections;
  };
  const CallContext::Outcome o = ctx.wait(fresh, deadline);
  w.waiting = ProgramWait::other;
  if (o == CallContext::Outcome::timed_out) {
    ctx.raise(ErrorCode::ERR_SOCK_TIMEOUT, "SocketAccept: no client within \\Time");
  }
  w.accepted_connections = w.server->connections();
  int& client = args.ref("ClientSocket").as_handle().id;
  w.sockets.erase(client);
  client = w.next_socket_id++;
  w.sockets[client] = RapidWorld::Socket{RapidWorld::SocketState::connected, true};
  if (args.present("ClientAddress")) {
    const std::string& peer = w.server->peer_address();
    args.ref("ClientAddress") = Value::string(peer == "127.0.0.1" ? w.pc_address : peer);
  }
}

RapidWorld::Socket& connected_client(RapidWorld& w, Arguments& args, CallContext& ctx,
                                     const char* routine) {
  RapidWorld::Socket& s = socket_of(w, args, "Socket", ctx);
  if (s.state != RapidWorld::SocketState::connected) {
    ctx.raise(ErrorCode::ERR_SOCK_STATE, std::string(routine) + ": the socket is not connected");
  }
  return s;
}

void socket_receive(RapidWorld& w, Arguments& args, CallContext& ctx) {
  connected_client(w, args, ctx, "SocketReceive");
  if (args.present("Data"))
    ctx.raise(ErrorCode::ERR_ARGVALERR, "SocketReceive \\Data: not in the cell");
  std::size_t want = 1;
  if (args.present("ReadNoOfBytes")) {
    const double n = number(args.get("ReadNoOfBytes"));
    if (!(n >= 1 && n <= static_cast<double>(rapid::rawbytes_capacity)) || n != std::floor(n)) {
      ctx.raise(ErrorCode::ERR_ARGVALERR, "SocketReceive \\ReadNoOfBytes: 1 to 1024");
    }
    want = static_cast<std::size_t>(n);
  }
  const double deadline = deadline_of(args, ctx);
  w.waiting = ProgramWait::receive;
  w.waiting_bytes = want;
  const CallContext::Outcome o = ctx.wait(
      [&w, want] { return w.server->buffered() >= want || w.server->peer_closed(); }, deadline);
  w.waiting = ProgramWait::other;
  if (w.server->buffered() < want) {
    if (o == CallContext::Outcome::timed_out) {
      ctx.raise(ErrorCode::ERR_SOCK_TIMEOUT, "SocketReceive: nothing within \\Time");
    }
    ctx.raise(ErrorCode::ERR_SOCK_CLOSED, "SocketReceive: the client closed the connection");
  }
  // Without \ReadNoOfBytes: what is there (up to the container's size).
  const std::size_t n = args.present("ReadNoOfBytes")
                            ? want
                            : std::min(w.server->buffered(), rapid::rawbytes_capacity);
  std::vector<std::byte> bytes(n);
  w.server->take(bytes.data(), n);
  if (args.present("RawData")) {
    rapid::RawBytes& raw = args.ref("RawData").as_rawbytes();
    for (std::size_t i = 0; i < n; ++i) raw.bytes[i] = static_cast<std::uint8_t>(bytes[i]);
    raw.length = n;
  } else if (args.present("Str")) {
    if (n > rapid::max_string_length) {
      ctx.raise(ErrorCode::ERR_STRTOOLONG, "SocketReceive \\Str: more than 80 characters");
    }
    args.ref("Str") = Value::string(std::string(reinterpret_cast<const char*>(bytes.data()), n));
  }
  if (args.present("NoRecBytes")) args.ref("NoRecBytes") = Value::num(static_cast<float>(n));
}

void socket_send(RapidWorld& w, Arguments& args, CallContext& ctx) {
  connected_client(w, args, ctx, "SocketSend");
  if (args.present("Data"))
    ctx.raise(ErrorCode::ERR_ARGVALERR, "SocketSend \\Data: not in the cell");
  std::vector<std::byte> bytes;
  if (args.present("RawData")) {
    const rapid::RawBytes& raw = args.get("RawData").as_rawbytes();
    std::size_t n = raw.length;
    if (args.present("NoOfBytes")) {
      const double k = number(args.get("NoOfBytes"));
      if (!(k >= 1 && k <= static_cast<double>(raw.length))) {
        ctx.raise(ErrorCode::ERR_ARGVALERR, "SocketSend \\NoOfBytes: 1 to RawBytesLen");
      }
      n = static_cast<std::size_t>(k);
    }
    for (std::size_t i = 0; i < n; ++i) bytes.push_back(static_cast<std::byte>(raw.bytes[i]));
  } else if (args.present("Str")) {
    for (const char c : args.get("Str").as_string()) bytes.push_back(static_cast<std::byte>(c));
  } else {
    ctx.raise(ErrorCode::ERR_ARGVALERR, "SocketSend: \\Str or \\RawData is needed");
  }
  if (!w.server->connected() || w.server->peer_closed()) {
    ctx.raise(ErrorCode::ERR_SOCK_CLOSED, "SocketSend: the client closed the connection");
  }
  w.output.transmit(bytes);
}

void socket_close(RapidWorld& w, Arguments& args, CallContext&) {
  int& id = args.ref("Socket").as_handle().id;
  const auto it = w.sockets.find(id);
  if (it != w.sockets.end()) {
    if (it->second.is_client) w.output.close_client();
    w.sockets.erase(it);
  }
  id = -1;  // closing a socket that was never created is no error
}

}  // namespace

double number(const Value& v) {
  if (std::holds_alternative<float>(v.storage())) return v.as_num();
  return v.as_dnum();
}

void add_socket_routines(rapid::Engine& engine, RapidWorld& w) {
  add_world_instructions(engine, w,
                         {{"SocketCreate", socket_create},
                          {"SocketBind", socket_bind},
                          {"SocketListen", socket_listen},
                          {"SocketAccept", socket_accept},
                          {"SocketReceive", socket_receive},
                          {"SocketSend", socket_send},
                          {"SocketClose", socket_close}});
}

}  // namespace contourd::cell
