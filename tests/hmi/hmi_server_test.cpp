// The HMI server over real sockets: what it serves, who may act, and what a hostile or broken
// client gets. A fake cycle feeds it records and answers its actions the way
// the real cycle does (a request is taken at the next record, which says the outcome).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "connection_hog.hpp"
#include "contourd/hmi/server.hpp"
#include "raw_http.hpp"

namespace contourd::hmi {
namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using net::ip::tcp;
using runtime::Fault;
using runtime::State;
using namespace std::chrono_literals;

constexpr const char* token = "test-token-0123456789abcdef";

/// Plays the cycle (one record every 10 ms) and the signal thread (reloads).
class FakeCycle final : public ActionTarget {
 public:
  FakeCycle(Feed& feed, SettingsBoard& board) : feed_(feed), board_(board) {
    thread_ = std::thread([this] { run(); });
  }
  ~FakeCycle() override {
    quit_.store(true);
    thread_.join();
  }
  void request_reset() override { reset_.store(true); }
  void request_stop() override { stop_.store(true); }
  void request_reload() override { reload_.store(true); }

  std::atomic<Fault> cause{Fault::none};  ///< a fault whose cause is present
  std::atomic<bool> neutral{true};
  std::atomic<int> reloads{0};

 private:
  void run() {
    std::uint64_t cycle = 0;
    State state = State::running;
    Fault latched = Fault::none;
    while (!quit_.load()) {
      runtime::TelemetryRecord r;
      r.cycle = cycle;
      r.t_s = 0.01 * static_cast<double>(cycle++);
      r.synced = true;
      r.link_connected = true;
      r.neutral = neutral.load();
      r.fault_now = cause.load();
      r.stop_requested = stop_.exchange(false);
      if (r.stop_requested && r.fault_now == Fault::none) r.fault_now = Fault::operator_stop;
      if (r.fault_now != Fault::none && state != State::fault) {
        state = State::fault;
        latched = r.fault_now;
      }
      r.reset_requested = reset_.exchange(false);
      if (r.reset_requested && state == State::fault && r.fault_now == Fault::none && r.neutral) {
        state = State::ready;
        latched = Fault::none;
      } else if (state == State::ready && r.neutral) {
        state = State::running;
      }
      r.state = state;
      r.fault = latched;
      r.dz_mm = std::sin(r.t_s);
      feed_.record(r);
      if (reload_.exchange(false)) {
        board_.reload_accepted(control::AxisGains{}, "gains and motion reloaded from test.yaml");
        reloads++;
      }
      std::this_thread::sleep_for(10ms);
    }
  }

  Feed& feed_;
  SettingsBoard& board_;
  std::atomic<bool> reset_{false}, stop_{false}, reload_{false}, quit_{false};
  std::thread thread_;
};

ServerOptions test_options(std::string with_token = token) {
  ServerOptions o;
  o.port = 0;
  o.token = std::move(with_token);
  o.version = "test";
  o.idle_timeout_s = 1.0;
  o.header_timeout_s = 2.0;
  o.client_timeout_s = 2.0;
  o.client_queue_messages = 8;
  o.client_send_buffer_bytes = 4096;
  o.max_actions_per_10_s = 20;
  o.action_timeout_s = 5.0;
  return o;
}

/// Waits up to `timeout` for `done`.
template <class F>
bool eventually(F done, std::chrono::milliseconds timeout = 20s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

using fakes::body_of;
using fakes::connect_to;
using fakes::status_of;
using fakes::talk;

std::string get(std::uint16_t port, const std::string& target, const std::string& method = "GET") {
  return talk(port,
              method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
}

std::string post(std::uint16_t port, const std::string& target, const std::string& headers = "") {
  return talk(port, "POST " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                        "\r\nConnection: close\r\nContent-Length: 0\r\n" + headers + "\r\n");
}

std::string with_token(const std::string& t = token) { return "X-Contourd-Token: " + t + "\r\n"; }

class HmiServer : public ::testing::Test {
 protected:
  void start(const ServerOptions& options = test_options()) {
    util::Result<std::unique_ptr<Server>> started = Server::start(options, feed_, board_, cycle_);
    ASSERT_TRUE(started.ok()) << started.error();
    server_ = started.take();
    port_ = server_->port();
    ASSERT_NE(port_, 0);
  }
  const ServerCounters& counters() const { return server_->counters(); }

  Feed feed_;
  SettingsBoard board_{control::AxisGains{}};
  FakeCycle cycle_{feed_, board_};
  std::unique_ptr<Server> server_;
  std::uint16_t port_ = 0;
};

/// A WebSocket client on the test's own io_context that counts what it receives.
struct Client {
  explicit Client(net::io_context& io) : ws(io) {}
  /// Connects from `from` (a loopback address: another client on the same machine).
  void start(std::uint16_t port, const std::string& from = "127.0.0.1") {
    tcp::socket& s = beast::get_lowest_layer(ws);
    s.open(tcp::v4());
    s.bind(tcp::endpoint(net::ip::make_address(from), 0));
    s.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
    ws.handshake("127.0.0.1:" + std::to_string(port), "/ws");
    read();
  }
  void read() {
    ws.async_read(buffer, [this](beast::error_code ec, std::size_t) {
      if (ec) {
        closed = true;
        return;
      }
      const std::string text = beast::buffers_to_string(buffer.data());
      buffer.consume(buffer.size());
      if (text.find("\"type\":\"sample\"") != std::string::npos) samples++;
      if (text.find("\"type\":\"info\"") != std::string::npos) infos++;
      if (text.find("\"type\":\"settings\"") != std::string::npos) settings++;
      read();
    });
  }
  websocket::stream<tcp::socket> ws;
  beast::flat_buffer buffer;
  std::atomic<int> samples{0}, infos{0}, settings{0};
  std::atomic<bool> closed{false};
};

TEST_F(HmiServer, ServesThePageItsStateAndNothingElse) {
  start();
  const std::string page = get(port_, "/");
  EXPECT_EQ(status_of(page), 200);
  EXPECT_NE(page.find("Content-Security-Policy: default-src 'none'"), std::string::npos);
  EXPECT_NE(body_of(page).find("<!DOCTYPE html>"), std::string::npos);
  EXPECT_EQ(status_of(get(port_, "/index.html")), 200);
  const std::string js = get(port_, "/hmi.js?v=1");
  EXPECT_EQ(status_of(js), 200);
  EXPECT_NE(js.find("Content-Type: text/javascript"), std::string::npos);
  EXPECT_EQ(status_of(get(port_, "/hmi.css")), 200);
  const std::string head = get(port_, "/", "HEAD");
  EXPECT_EQ(status_of(head), 200);
  EXPECT_EQ(body_of(head), "");
  EXPECT_EQ(status_of(get(port_, "/", "PUT")), 405);
  const std::string state = get(port_, "/api/state");
  EXPECT_EQ(status_of(state), 200);
  EXPECT_NE(body_of(state).find("\"info\":{\"type\":\"info\""), std::string::npos);

  // Traversal in every spelling: nothing outside the page's own files, no file content.
  for (const char* target :
       {"/../../../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/hmi.js/../../../etc/passwd",
        "//etc/passwd", "/..%2f..%2fetc%2fpasswd", "/page/index.html", "/etc/passwd", "/./hmi.js",
        "/HMI.JS", "/hmi.js%00.html", "/proc/self/environ"}) {
    const std::string r = get(port_, target);
    EXPECT_EQ(status_of(r), 404) << target;
    EXPECT_EQ(r.find("root:"), std::string::npos) << target;
  }
}

TEST_F(HmiServer, ActionsNeedTheTokenFromThisOrigin) {
  start();
  ASSERT_TRUE(eventually([&] { return feed_.latest().records > 2; }));
  const std::string reset = "/api/action/reset";
  EXPECT_EQ(status_of(post(port_, reset)), 401);
  EXPECT_EQ(status_of(post(port_, reset, with_token("wrong-token-0123456789abcd"))), 401);
  EXPECT_EQ(status_of(post(port_, reset, with_token(std::string(token) + "x"))), 401);
  EXPECT_EQ(status_of(post(port_, reset, with_token() + "Origin: http://evil.example\r\n")), 403);
  EXPECT_EQ(status_of(post(port_, "/api/action/format-disk", with_token())), 404);
  EXPECT_EQ(status_of(get(port_, reset)), 405);

  // Running: nothing to reset. Stop latches operator_stop; reset needs the cause gone.
  const std::string no_fault = post(port_, reset, with_token());
  EXPECT_EQ(status_of(no_fault), 409);
  EXPECT_NE(body_of(no_fault).find("no fault is latched"), std::string::npos) << no_fault;
  const std::string same_origin = "Origin: http://127.0.0.1:" + std::to_string(port_) + "\r\n";
  const std::string stop = post(port_, "/api/action/stop", with_token() + same_origin);
  EXPECT_EQ(status_of(stop), 200) << stop;
  EXPECT_NE(body_of(stop).find("operator_stop latched"), std::string::npos) << stop;
  cycle_.cause.store(Fault::contact_lost);
  const std::string kept = post(port_, reset, with_token());
  EXPECT_EQ(status_of(kept), 409) << kept;
  EXPECT_NE(body_of(kept).find("cause is still there (contact_lost)"), std::string::npos) << kept;
  cycle_.cause.store(Fault::none);
  cycle_.neutral.store(false);
  const std::string stick = post(port_, reset, with_token());
  EXPECT_NE(body_of(stick).find("stick is not in neutral"), std::string::npos) << stick;
  cycle_.neutral.store(true);
  const std::string cleared = post(port_, reset, with_token());
  EXPECT_EQ(status_of(cleared), 200) << cleared;
  EXPECT_NE(body_of(cleared).find("fault cleared"), std::string::npos) << cleared;

  const std::string reload = post(port_, "/api/action/reload", with_token());
  EXPECT_EQ(status_of(reload), 200) << reload;
  EXPECT_NE(body_of(reload).find("reloaded from test.yaml"), std::string::npos) << reload;
  EXPECT_EQ(cycle_.reloads.load(), 1);
  EXPECT_EQ(counters().actions_accepted.load(), 3u);
}

TEST_F(HmiServer, WithoutATokenThePageIsReadOnly) {
  start(test_options(""));
  const std::string r = post(port_, "/api/action/stop", with_token());
  EXPECT_EQ(status_of(r), 403);
  EXPECT_NE(body_of(r).find("read-only"), std::string::npos);
  EXPECT_NE(body_of(get(port_, "/api/state")).find("\"actions_enabled\":false"), std::string::npos);
  EXPECT_EQ(counters().actions_accepted.load(), 0u);
}

TEST_F(HmiServer, GuessingTheTokenIsRateLimitedAndLoggedBoundedly) {
  start();
  const std::uint64_t lines_before = counters().log_lines.load();
  int refused = 0, throttled = 0;
  for (int i = 0; i < 60; ++i) {
    const int s =
        status_of(post(port_, "/api/action/stop", with_token("guess-" + std::to_string(i))));
    refused += s == 401;
    throttled += s == 429;
  }
  EXPECT_EQ(refused, 5);  // max_failed_actions_per_10_s: then the token is not even compared
  EXPECT_EQ(throttled, 55);
  // One line per refused guess, one for the flood.
  EXPECT_LE(counters().log_lines.load() - lines_before, 6u);
  EXPECT_EQ(feed_.latest().last.state, State::running);  // no guess stopped anything
}

TEST_F(HmiServer, NeitherCrossSitePostsNorAGuesserSpendTheOperatorsBudget) {
  // A page elsewhere posting without a token, and a guesser on another address (127.0.0.2):
  // the operator on 127.0.0.1 still gets every Stop.
  start();
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(status_of(post(port_, "/api/action/stop", "Origin: http://evil.example\r\n")), 403);
  }
  for (int i = 0; i < 20; ++i) {
    const int from_elsewhere = fakes::connect_to(port_, 0, "127.0.0.2");
    ASSERT_GE(from_elsewhere, 0);
    const std::string guess =
        "POST /api/action/stop HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port_) +
        "\r\nConnection: close\r\nContent-Length: 0\r\n" + with_token("guess") + "\r\n";
    ::send(from_elsewhere, guess.data(), guess.size(), MSG_NOSIGNAL);
    char c;
    while (::recv(from_elsewhere, &c, 1, 0) > 0) {
    }
    ::close(from_elsewhere);
  }
  for (int i = 0; i < 5; ++i) {
    const std::string reply = post(port_, "/api/action/stop", with_token());
    EXPECT_EQ(status_of(reply), 200) << reply;
  }
}

TEST_F(HmiServer, FiftyClientsAtOnceAllGetTheStream) {
  start();
  net::io_context io;
  std::vector<std::unique_ptr<Client>> clients;
  for (int i = 0; i < 50; ++i) {  // four to a client address, its limit
    clients.push_back(std::make_unique<Client>(io));
    clients.back()->start(port_, "127.0.0." + std::to_string(10 + i / 4));
  }
  std::thread runner([&] { io.run(); });
  const bool all = eventually([&] {
    for (const auto& c : clients) {
      if (c->samples.load() < 10) return false;
    }
    return true;
  });
  EXPECT_TRUE(all);
  EXPECT_EQ(counters().clients_open.load(), 50u);
  EXPECT_EQ(counters().clients_dropped.load(), 0u);
  for (const auto& c : clients) {
    EXPECT_EQ(c->infos.load(), 1);
    EXPECT_GE(c->settings.load(), 1);
  }
  net::post(io, [&] {
    for (auto& c : clients) beast::get_lowest_layer(c->ws).close();
  });
  runner.join();
  EXPECT_TRUE(eventually([&] { return counters().clients_open.load() == 0; }));
  EXPECT_EQ(status_of(get(port_, "/")), 200);
}

TEST_F(HmiServer, AClientThatNeverReadsIsDroppedWithDefaultBuffersAndTheOthersGoOn) {
  start();
  // The stalled one: a WebSocket handshake by hand, then never a read, the kernel's default
  // buffers: it never sees the server's ping, so it is dropped client_timeout_s (2 s here) after
  // its last word, long before its buffers could fill.
  const int stalled = fakes::open_websocket(port_);
  ASSERT_GE(stalled, 0);
  const auto opened = std::chrono::steady_clock::now();

  net::io_context io;
  Client reader(io);
  reader.start(port_);
  std::thread runner([&] { io.run(); });
  EXPECT_TRUE(eventually([&] { return counters().clients_dropped.load() >= 1; }, 30s));
  const double dropped_after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - opened).count();
  std::printf("the client that never reads: dropped after %.2f s\n", dropped_after_s);
  // The reader answers the pings (Beast does, as a browser does) and goes on streaming.
  const int after_drop = reader.samples.load();
  EXPECT_TRUE(eventually([&] { return reader.samples.load() >= after_drop + 60; }));
  EXPECT_FALSE(reader.closed.load());
  EXPECT_EQ(counters().clients_open.load(), 1u);
  EXPECT_EQ(counters().clients_dropped.load(), 1u) << "the reader is never dropped";
  net::post(io, [&] { beast::get_lowest_layer(reader.ws).close(); });
  runner.join();
  ::close(stalled);
}

TEST_F(HmiServer, AClientThatTalksButNeverReadsIsDroppedOnceItsBuffersAreFull) {
  start();
  // It answers nothing, but keeps sending (masked pings): its words reset the ping's clock, so
  // the bound is its socket: once full, a write taking no byte for client_timeout_s drops it.
  const int talker = fakes::open_websocket(port_, 2048);
  ASSERT_GE(talker, 0);
  const unsigned char ping[6] = {0x89, 0x80, 1, 2, 3, 4};  // FIN ping, masked, empty
  std::atomic<bool> quit{false};
  std::thread chatter([&] {
    while (!quit.load()) {
      ::send(talker, ping, sizeof ping, MSG_NOSIGNAL);
      std::this_thread::sleep_for(200ms);
    }
  });
  EXPECT_TRUE(eventually([&] { return counters().clients_dropped.load() >= 1; }, 90s));
  quit.store(true);
  chatter.join();
  ::close(talker);
}

TEST_F(HmiServer, MalformedOversizedAndIdleRequestsAreAnsweredOrDropped) {
  start();
  EXPECT_EQ(status_of(talk(port_, std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03", 11) +
                                      "\r\n\r\n")),
            400);
  EXPECT_EQ(status_of(talk(port_, "GET /\r\n\r\n")), 400);  // HTTP/0.9
  EXPECT_EQ(status_of(talk(port_, "GET / HTTP/1.1\r\nHost: x\r\nX-Pad: " + std::string(20000, 'a') +
                                      "\r\n\r\n")),
            431);
  EXPECT_EQ(status_of(talk(port_,
                           "POST /api/action/stop HTTP/1.1\r\nHost: x\r\n"
                           "Content-Length: 100000\r\n\r\n" +
                               std::string(2000, 'b'))),
            413);
  EXPECT_EQ(status_of(talk(port_, "GET / HTTP/1.1\r\nHost: x\r\nContent-Length: -1\r\n\r\n")), 400);
  // A client that opens and says nothing is closed after idle_timeout_s (1 s here).
  const int idle = connect_to(port_);
  char c;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(::recv(idle, &c, 1, 0), 0);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 9s);  // closed, not our own 10 s timeout
  ::close(idle);
  // A WebSocket from another site's page is refused.
  const std::string cross =
      talk(port_, fakes::websocket_upgrade("Origin: http://evil.example\r\n"));
  EXPECT_EQ(status_of(cross), 403);

  // A flood of bad requests: each answered, the log bounded.
  const std::uint64_t lines_before = counters().log_lines.load();
  for (int i = 0; i < 200; ++i) EXPECT_EQ(status_of(talk(port_, "BREW /pot HTCPCP\r\n\r\n")), 400);
  EXPECT_LE(counters().log_lines.load() - lines_before, 2u);
  EXPECT_GE(counters().bad_requests.load(), 205u);
  EXPECT_EQ(status_of(get(port_, "/")), 200);
}

TEST_F(HmiServer, ASlowSenderIsClosedAtTheHeaderDeadline) {
  start();
  // One header byte every 100 ms, never the end: closed header_timeout_s (2 s) after the first.
  const int slow = connect_to(port_);
  ASSERT_GE(slow, 0);
  const std::string start_line = "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ";
  ::send(slow, start_line.data(), start_line.size(), MSG_NOSIGNAL);
  const auto t0 = std::chrono::steady_clock::now();
  bool closed = false;
  while (!closed && std::chrono::steady_clock::now() - t0 < 30s) {
    closed = ::send(slow, "a", 1, MSG_NOSIGNAL) < 0;
    pollfd p{slow, POLLIN, 0};
    if (::poll(&p, 1, 100) > 0) {
      char c;
      closed = ::recv(slow, &c, 1, MSG_DONTWAIT) <= 0;
    }
  }
  const double after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(closed) << "still open after " << after_s << " s";
  std::printf("a slow sender: closed after %.2f s\n", after_s);
  ::close(slow);
  // The HMI thread counts the close as it makes it: the client may see the close first (under
  // a sanitizer, by a scheduling slice). Wait for the count, bounded.
  for (int i = 0; i < 200 && counters().bad_requests.load() < 1u; ++i)
    std::this_thread::sleep_for(10ms);
  EXPECT_GE(counters().bad_requests.load(), 1u);
  EXPECT_EQ(status_of(get(port_, "/")), 200);
}

TEST_F(HmiServer, OneClientHoldsItsLimitAndNoMore) {
  ServerOptions o = test_options();
  o.idle_timeout_s = 30;
  o.max_connections = 10;
  o.max_connections_per_address = 6;
  start(o);
  // 127.0.0.2 opens 12: it holds 6 (a seventh takes its own oldest idle one).
  std::vector<int> held;
  for (int i = 0; i < 12; ++i) held.push_back(connect_to(port_, 0, "127.0.0.2"));
  ASSERT_TRUE(eventually([&] { return counters().connections_evicted.load() == 6; }));
  EXPECT_EQ(counters().connections_open.load(), 6u);
  // 127.0.0.3 fills the rest (4), then takes one of 127.0.0.2's (6 against 4); at 5 against 5
  // nobody holds two more than it, so its sixth is refused.
  for (int i = 0; i < 5; ++i) held.push_back(connect_to(port_, 0, "127.0.0.3"));
  ASSERT_TRUE(eventually([&] { return counters().connections_evicted.load() == 7; }));
  ASSERT_TRUE(eventually([&] { return counters().connections_open.load() == 10; }));
  const int refused = connect_to(port_, 0, "127.0.0.3");
  char c;
  EXPECT_LE(::recv(refused, &c, 1, 0), 0);  // closed at once
  ::close(refused);
  EXPECT_GE(counters().connections_refused.load(), 1u);
  // A newcomer holding none takes an idle one of the biggest holder and gets the page.
  EXPECT_EQ(status_of(talk(port_, "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n",
                           "127.0.0.4")),
            200);
  // This PC (127.0.0.1 to 127.0.0.1) has its own reserve as well.
  EXPECT_EQ(status_of(get(port_, "/")), 200);
  for (const int fd : held) ::close(fd);
  EXPECT_TRUE(eventually([&] { return counters().connections_open.load() == 0; }));
}

TEST_F(HmiServer, IdleAndSlowConnectionsFromManyClientsNeverLockTheOperatorOut) {
  ServerOptions o = test_options();
  // Neither the hog's silent ones nor its slow ones time out during the test: room must be made.
  o.idle_timeout_s = 60;
  o.header_timeout_s = 60;
  start(o);
  // Eight clients, 16 connections each (their limit): every one of the 128 taken, and each one
  // reopened as soon as the server closes it.
  std::vector<std::string> hogs;
  for (int i = 2; i < 10; ++i) hogs.push_back("127.0.0." + std::to_string(i));
  fakes::ConnectionHog hog(port_, hogs, 16);
  ASSERT_TRUE(eventually([&] { return counters().connections_open.load() >= 128; }))
      << counters().connections_open.load();
  std::this_thread::sleep_for(500ms);

  // The operator on this PC and one elsewhere on the network: every page and every Stop answered.
  const std::string close = "Connection: close\r\n\r\n";
  int pages = 0, stops = 0;
  for (int i = 0; i < 10; ++i) {
    for (const char* from : {"127.0.0.1", "127.0.0.30"}) {
      pages += status_of(talk(port_, "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n" + close, from)) == 200;
      const std::string stop =
          talk(port_,
               "POST /api/action/stop HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port_) +
                   "\r\nContent-Length: 0\r\n" + with_token() + close,
               from);
      stops += status_of(stop) == 200;
    }
    std::this_thread::sleep_for(100ms);
  }
  EXPECT_EQ(pages, 20);
  EXPECT_EQ(stops, 20);
  EXPECT_GE(counters().connections_evicted.load(), 1u);
  EXPECT_GE(hog.reopened.load(), 128);
  std::printf("hog: %d connections opened, %lu evicted, %lu refused\n", hog.reopened.load(),
              static_cast<unsigned long>(counters().connections_evicted.load()),
              static_cast<unsigned long>(counters().connections_refused.load()));
}

TEST_F(HmiServer, WebSocketsHaveALimitPerClientAndTheOperatorsShare) {
  start();
  // One client opening ten pages keeps its newest four.
  std::vector<int> mine;
  for (int i = 0; i < 10; ++i) mine.push_back(fakes::open_websocket(port_, 0, "127.0.0.2"));
  for (const int fd : mine) ASSERT_GE(fd, 0);
  ASSERT_TRUE(eventually([&] { return counters().clients_open.load() == 4; }))
      << counters().clients_open.load();
  // Every WebSocket taken (24 more clients at their limit): the operator's page still streams,
  // and so does one more client elsewhere, each in place of one of the biggest holders'.
  std::vector<int> others;
  for (int a = 3; a < 27; ++a) {
    const std::string from = "127.0.0." + std::to_string(a);
    for (int i = 0; i < 4; ++i) others.push_back(fakes::open_websocket(port_, 0, from.c_str()));
  }
  ASSERT_TRUE(eventually([&] { return counters().clients_open.load() == 96; }))
      << counters().clients_open.load();
  net::io_context io;
  Client operator_page(io), elsewhere(io);
  operator_page.start(port_);
  elsewhere.start(port_, "127.0.0.40");
  std::thread runner([&] { io.run(); });
  EXPECT_TRUE(eventually(
      [&] { return operator_page.samples.load() >= 10 && elsewhere.samples.load() >= 10; }));
  EXPECT_EQ(counters().clients_open.load(), 96u);
  EXPECT_FALSE(operator_page.closed.load());
  net::post(io, [&] {
    beast::get_lowest_layer(operator_page.ws).close();
    beast::get_lowest_layer(elsewhere.ws).close();
  });
  runner.join();
  for (const int fd : mine) ::close(fd);
  for (const int fd : others) ::close(fd);
}

/// A self-signed certificate for 127.0.0.1 and its key (mode 0600) in a new temp dir, made by
/// Debian's openssl.
struct Certificate {
  Certificate() {
    char d[] = "/tmp/contourd-tls-XXXXXX";
    if (::mkdtemp(d) == nullptr) return;
    dir = d;
    cert = dir + "/hmi.crt";
    key = dir + "/hmi.key";
    const std::string make =
        "openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 2 "
        "-subj /CN=127.0.0.1 -addext subjectAltName=IP:127.0.0.1 -keyout " +
        key + " -out " + cert + " 2>" + dir + "/openssl.log";
    made = std::system(make.c_str()) == 0 && ::chmod(key.c_str(), 0600) == 0;
  }
  ~Certificate() {
    std::error_code ignored;  // a left-over temp dir is no test result
    if (!dir.empty()) std::filesystem::remove_all(dir, ignored);
  }
  std::string dir, cert, key;
  bool made = false;
};

/// One HTTPS exchange: `raw` sent, the answer read to its end; the server's certificate is
/// verified against `ca` and the name 127.0.0.1 ("" when the handshake fails).
std::string talk_tls(std::uint16_t port, const std::string& raw, const std::string& ca) {
  net::io_context io;
  net::ssl::context ctx(net::ssl::context::tls_client);
  ctx.load_verify_file(ca);
  ctx.set_verify_mode(net::ssl::verify_peer);
  beast::ssl_stream<beast::tcp_stream> s(io, ctx);
  s.set_verify_callback(net::ssl::host_name_verification("127.0.0.1"));
  beast::get_lowest_layer(s).expires_after(10s);
  beast::error_code ec;
  beast::get_lowest_layer(s).connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port), ec);
  if (ec) return "";
  s.handshake(net::ssl::stream_base::client, ec);
  if (ec) return "";
  net::write(s, net::buffer(raw), ec);
  std::string got;
  char buf[4096];
  for (;;) {
    const std::size_t n = s.read_some(net::buffer(buf), ec);
    got.append(buf, n);
    if (ec) break;  // the server closed (with or without TLS's close_notify)
  }
  return got;
}

TEST_F(HmiServer, OverTlsThePageTheStreamAndTheActionsAreHttpsAndWssOnly) {
  Certificate c;
  ASSERT_TRUE(c.made) << "openssl could not make a certificate (see " << c.dir << ")";
  ServerOptions o = test_options();
  o.tls_cert_file = c.cert;
  o.tls_key_file = c.key;
  start(o);
  EXPECT_EQ(server_->url(), "https://127.0.0.1:" + std::to_string(port_) + "/");
  const std::string host = "Host: 127.0.0.1:" + std::to_string(port_) + "\r\n";
  const std::string page =
      talk_tls(port_, "GET / HTTP/1.1\r\n" + host + "Connection: close\r\n\r\n", c.cert);
  EXPECT_EQ(status_of(page), 200) << page.substr(0, 200);
  EXPECT_NE(body_of(page).find("<!DOCTYPE html>"), std::string::npos);

  // Plain HTTP to the HTTPS port: no answer, the connection closed, counted.
  const std::uint64_t bad_before = counters().bad_requests.load();
  EXPECT_EQ(status_of(get(port_, "/")), 0);
  EXPECT_TRUE(eventually([&] { return counters().bad_requests.load() > bad_before; }));

  // The origin of a page over TLS is https://: the http:// one is another site.
  ASSERT_TRUE(eventually([&] { return feed_.latest().records > 2; }));
  const std::string post = "POST /api/action/stop HTTP/1.1\r\n" + host + with_token() +
                           "Connection: close\r\nContent-Length: 0\r\n";
  EXPECT_EQ(
      status_of(talk_tls(
          port_, post + "Origin: http://127.0.0.1:" + std::to_string(port_) + "\r\n\r\n", c.cert)),
      403);
  const std::string stop = talk_tls(
      port_, post + "Origin: https://127.0.0.1:" + std::to_string(port_) + "\r\n\r\n", c.cert);
  EXPECT_EQ(status_of(stop), 200) << stop;
  EXPECT_NE(body_of(stop).find("operator_stop latched"), std::string::npos) << stop;

  // WSS: the stream, verified against the certificate.
  net::io_context io;
  net::ssl::context ctx(net::ssl::context::tls_client);
  ctx.load_verify_file(c.cert);
  ctx.set_verify_mode(net::ssl::verify_peer);
  websocket::stream<beast::ssl_stream<tcp::socket>> ws(io, ctx);
  ws.next_layer().set_verify_callback(net::ssl::host_name_verification("127.0.0.1"));
  beast::get_lowest_layer(ws).connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port_));
  ws.next_layer().handshake(net::ssl::stream_base::client);
  ws.set_option(websocket::stream_base::decorator([this](websocket::request_type& req) {
    req.set(beast::http::field::origin, "https://127.0.0.1:" + std::to_string(port_));
  }));
  ws.handshake("127.0.0.1:" + std::to_string(port_), "/ws");
  int samples = 0;
  beast::flat_buffer buffer;
  for (int i = 0; i < 50 && samples < 5; ++i) {
    ws.read(buffer);
    samples +=
        beast::buffers_to_string(buffer.data()).find("\"type\":\"sample\"") != std::string::npos;
    buffer.consume(buffer.size());
  }
  EXPECT_EQ(samples, 5);
  EXPECT_EQ(counters().clients_open.load(), 1u);
  beast::get_lowest_layer(ws).close();
}

TEST(HmiTls, ABadCertificateOrKeyStopsTheStartWithOneClearError) {
  Certificate c;
  ASSERT_TRUE(c.made);
  Certificate other;
  ASSERT_TRUE(other.made);
  Feed feed;
  SettingsBoard board{control::AxisGains{}};
  FakeCycle cycle(feed, board);
  const auto start_with = [&](const std::string& cert, const std::string& key) {
    ServerOptions o = test_options();
    o.tls_cert_file = cert;
    o.tls_key_file = key;
    util::Result<std::unique_ptr<Server>> s = Server::start(o, feed, board, cycle);
    return s.ok() ? std::string() : s.error();
  };
  EXPECT_EQ(start_with(c.cert, c.key), "");
  ASSERT_EQ(::chmod(c.key.c_str(), 0640), 0);
  EXPECT_EQ(start_with(c.cert, c.key),
            "hmi.tls.key_file " + c.key +
                ": mode 0640 lets its group or others at the private key; allowed: readable by "
                "its owner only (run `chmod 600 " +
                c.key + "`)");
  ASSERT_EQ(::chmod(c.key.c_str(), 0600), 0);
  EXPECT_NE(
      start_with(c.cert, other.key)
          .find("hmi.tls.key_file " + other.key + ": not the key of hmi.tls.cert_file " + c.cert),
      std::string::npos);
  EXPECT_NE(start_with(c.key, c.key)
                .find("hmi.tls.cert_file " + c.key + ": not a PEM certificate OpenSSL accepts"),
            std::string::npos);
  EXPECT_NE(start_with(c.cert, "/no/such.key").find("hmi.tls.key_file /no/such.key: cannot read"),
            std::string::npos);
  EXPECT_NE(start_with(c.cert, "").find("hmi.tls.key_file: missing"), std::string::npos);
  EXPECT_NE(start_with(c.cert, "/dev/zero").find("not a regular file"), std::string::npos);
}

TEST(HmiServerStart, ATakenPortIsOneClearError) {
  Feed feed;
  SettingsBoard board{control::AxisGains{}};
  FakeCycle cycle(feed, board);
  util::Result<std::unique_ptr<Server>> started = Server::start(test_options(), feed, board, cycle);
  ASSERT_TRUE(started.ok()) << started.error();
  const Server& first = *started.value();
  ServerOptions o = test_options();
  o.port = first.port();
  const util::Result<std::unique_ptr<Server>> second = Server::start(o, feed, board, cycle);
  ASSERT_FALSE(second.ok()) << "a second server on the same port started";
  EXPECT_EQ(second.error(), "hmi.listen 127.0.0.1:" + std::to_string(o.port) +
                                ": cannot listen: Address already in use");
  EXPECT_EQ(first.url(), "http://127.0.0.1:" + std::to_string(first.port()) + "/");
}

TEST_F(HmiServer, AForeignHostGetsNothingNotEvenTheWebSocket) {
  // DNS rebinding: an attacker's name resolving to this PC, the browser's Origin matching it.
  start();
  const auto foreign = [&](const std::string& target) {
    return talk(port_, "GET " + target + " HTTP/1.1\r\nHost: rebind.example:" +
                           std::to_string(port_) + "\r\nConnection: close\r\n\r\n");
  };
  EXPECT_EQ(status_of(foreign("/")), 403);
  EXPECT_EQ(status_of(foreign("/api/state")), 403);
  const std::string upgrade =
      "GET /ws HTTP/1.1\r\nHost: rebind.example\r\nUpgrade: websocket\r\nConnection: "
      "Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: "
      "13\r\nOrigin: http://rebind.example\r\n\r\n";
  EXPECT_EQ(status_of(talk(port_, upgrade)), 403);
  EXPECT_EQ(status_of(post(port_, "/api/action/stop", with_token())), 200) << "ours still work";
}

TEST_F(HmiServer, AllowedHostsNameTheServersNames) {
  ServerOptions o = test_options();
  o.allowed_hosts = {"cell-pc.example"};
  start(o);
  EXPECT_EQ(status_of(talk(port_,
                           "GET / HTTP/1.1\r\nHost: cell-pc.example:8080\r\nConnection: "
                           "close\r\n\r\n")),
            200);
  EXPECT_EQ(status_of(get(port_, "/")), 403) << "127.0.0.1 is not in the list given";
}

TEST(HmiNetwork, APageBeyondThisPcIsWarnedOfAndItsUrlCanBeOpened) {
  EXPECT_EQ(network_warning("127.0.0.1"), "");
  EXPECT_EQ(network_warning("127.0.0.2"), "");
  EXPECT_EQ(network_warning("::1"), "");
  EXPECT_EQ(network_warning("localhost"), "");
  for (const char* open : {"0.0.0.0", "::", "192.168.1.20"}) {
    const std::string w = network_warning(open);
    EXPECT_EQ(w.rfind(std::string("hmi.listen ") + open +
                          ": the page is open to the network in "
                          "plain HTTP (no TLS)",
                      0),
              0u)
        << w;
    EXPECT_NE(w.find("the token"), std::string::npos);
  }
  // Every interface: the URL names this machine, not 0.0.0.0.
  ServerOptions o = test_options();
  o.address = "0.0.0.0";
  Feed feed;
  SettingsBoard board{control::AxisGains{}};
  FakeCycle cycle(feed, board);
  util::Result<std::unique_ptr<Server>> s = Server::start(o, feed, board, cycle);
  ASSERT_TRUE(s.ok()) << s.error();
  std::array<char, 256> host{};
  ASSERT_EQ(::gethostname(host.data(), host.size() - 1), 0);
  EXPECT_EQ(s.value()->url(),
            "http://" + std::string(host.data()) + ":" + std::to_string(s.value()->port()) + "/");
}

// A token file written as an administrator would, with this mode.
void write_token(const std::string& path, const std::string& text, mode_t mode = 0600) {
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  ::chmod(path.c_str(), mode);
}

TEST(HmiTokenFile, IsReadOrRefusedWithItsPath) {
  char dir[] = "/tmp/contourd-token-XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/token";
  const util::Result<std::string> missing = read_token_file(path);
  EXPECT_FALSE(missing.ok());
  EXPECT_EQ(missing.error(), "hmi.token_file " + path + ": cannot read: No such file or directory");
  write_token(path, "  short\n");
  const util::Result<std::string> short_token = read_token_file(path);
  EXPECT_FALSE(short_token.ok());
  EXPECT_EQ(short_token.error(),
            "hmi.token_file " + path +
                ": the first line must hold the token, 16 characters or more with at least 8 "
                "different ones (make one with `contourd --make-token FILE`)");
  write_token(path, "aaaaaaaaaaaaaaaaaaaa\n");  // long enough, no variety
  EXPECT_FALSE(read_token_file(path).ok());
  write_token(path, "  0123456789abcdefXYZ \nsecond line\n");
  const util::Result<std::string> token = read_token_file(path);
  ASSERT_TRUE(token.ok()) << token.error();
  EXPECT_EQ(token.value(), "0123456789abcdefXYZ");
  std::remove(path.c_str());
  ::rmdir(dir);
}

TEST(HmiTokenFile, IsAKeyItsOwnerAloneCanRead) {
  char dir[] = "/tmp/contourd-token-XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/token";
  for (const mode_t mode : {0644, 0666, 0640, 0604}) {
    write_token(path, "0123456789abcdefXYZ\n", mode);
    const util::Result<std::string> open_to_others = read_token_file(path);
    ASSERT_FALSE(open_to_others.ok()) << std::oct << mode;
    char octal[8];
    std::snprintf(octal, sizeof octal, "%04o", static_cast<unsigned>(mode));
    EXPECT_EQ(open_to_others.error(), "hmi.token_file " + path + ": mode " + octal +
                                          " lets its group or others at the token; allowed: "
                                          "readable by its owner only (run `chmod 600 " +
                                          path + "`)");
  }
  std::remove(path.c_str());
  // Not a regular file: a directory, /dev/zero (which would never end).
  EXPECT_NE(read_token_file(dir).error().find("not a regular file"), std::string::npos);
  EXPECT_NE(read_token_file("/dev/zero").error().find("not a regular file"), std::string::npos);
  // Longer than a token file: refused after a bounded read.
  write_token(path, std::string(10000, 'x') + "\n");
  EXPECT_NE(read_token_file(path).error().find("more than 4096 bytes"), std::string::npos);
  std::remove(path.c_str());
  ::rmdir(dir);
}

TEST(HmiTokenFile, MakeTokenWritesANewRandomOneForItsOwnerAlone) {
  char dir[] = "/tmp/contourd-token-XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/token";
  const util::Result<std::string> made = make_token_file(path);
  ASSERT_TRUE(made.ok()) << made.error();
  EXPECT_EQ(made.value().size(), 32u);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const util::Result<std::string> read = read_token_file(path);
  ASSERT_TRUE(read.ok()) << read.error();
  EXPECT_EQ(read.value(), made.value());
  // Never over an existing file; and another one differs.
  EXPECT_NE(make_token_file(path).error().find("File exists"), std::string::npos);
  const std::string other = std::string(dir) + "/other";
  const util::Result<std::string> second = make_token_file(other);
  ASSERT_TRUE(second.ok());
  EXPECT_NE(second.value(), made.value());
  std::remove(path.c_str());
  std::remove(other.c_str());
  ::rmdir(dir);
}

}  // namespace
}  // namespace contourd::hmi
