#pragma once
// One page's WebSocket: the server pushes info, settings and samples; the page sends nothing
// (what it sends is read and dropped, up to 1 KiB a message). Each client has a bounded queue: a
// client that falls that far behind (a stalled browser, a peer that never reads, once its kernel
// buffer of client_send_buffer_bytes is full) is dropped, never waited for.
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/websocket/stream.hpp>
#include <deque>
#include <memory>
#include <string>

#include "server_impl.hpp"

namespace contourd::hmi {

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(boost::beast::tcp_stream&& stream, Server::Impl& server, ConnectionSlot slot,
            std::string peer);
  ~WsSession();
  /// Completes the handshake of `request` (an upgrade already checked by the HTTP session).
  void start(const boost::beast::http::request<boost::beast::http::string_body>& request);
  /// Queues `message`; drops the client when its queue is full.
  void send(const std::shared_ptr<const std::string>& message);
  void close();

 private:
  void read();
  void write();

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  Server::Impl& server_;
  ConnectionSlot slot_;
  std::string peer_;
  boost::beast::flat_buffer incoming_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  bool open_ = false;
  bool writing_ = false;
  bool counted_ = false;
};

}  // namespace contourd::hmi
