#include "cell_fixture.hpp"

#include "egm.pb.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace contourd::cell::test {

std::string source_path(const std::string& relative) {
  return std::string(CONTOURD_SOURCE_DIR) + "/" + relative;
}

ToolModel shipped_tool() {
  const auto t = load_tool_model(source_path("src/cell/presets/tool.yaml"));
  if (!t.ok()) throw std::runtime_error(t.error());
  return t.value();
}

CellPreset shipped_preset(const std::string& name) {
  const auto p = load_preset(source_path("src/cell/presets/" + name + ".yaml"));
  if (!p.ok()) throw std::runtime_error(p.error());
  return p.value();
}

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "contour-cell-test-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string TempDir::write(const std::string& name, const std::string& content) const {
  const std::string p = file(name);
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

SurfaceSpec flat_surface(double size_mm) {
  GridSpec g;
  g.dx_mm = size_mm;
  g.dy_mm = size_mm;
  g.z_mm = {{0.0, 0.0}, {0.0, 0.0}};
  SurfaceSpec s;
  s.shape = g;
  // Off the grid's vertices: a sphere resting on one would touch two facets at once.
  s.start_mm = std::array<double, 2>{0.5 * size_mm + 7.0, 0.5 * size_mm + 7.0};
  return s;
}

SurfaceSpec paper_object() {
  SurfaceSpec s;
  s.shape = SineSpec{500.0, 70.0, 10.0, 500.0};
  return s;
}

protocol::CommandFrame motion_frame(std::uint32_t seq, double move_time_s, double ddx, double ddy,
                                    double ddz, double dz, double dtheta_x, double dtheta_y) {
  protocol::CommandFrame c;
  c.seq = seq;
  c.ddx_mm = static_cast<float>(ddx);
  c.ddy_mm = static_cast<float>(ddy);
  c.ddz_mm = static_cast<float>(ddz);
  c.dz_mm = static_cast<float>(dz);
  c.dtheta_x_deg = static_cast<float>(dtheta_x);
  c.dtheta_y_deg = static_cast<float>(dtheta_y);
  c.move_time_s = static_cast<float>(move_time_s);
  c.flags = protocol::flag_motion;
  return c;
}

TestClient::TestClient(std::uint16_t port, const char* from_address) {
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (from_address != nullptr) {
    // Another loopback address (127/8 is all loopback): a client the robot must refuse.
    sockaddr_in local{};
    local.sin_family = AF_INET;
    ::inet_pton(AF_INET, from_address, &local.sin_addr);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) {
      throw std::runtime_error(std::string("cannot bind the test client to ") + from_address);
    }
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    throw std::runtime_error("cannot connect to the cell");
  }
  const int one = 1;
  ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

TestClient::~TestClient() { close(); }

void TestClient::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void TestClient::send(const protocol::CommandFrame& c) { send_raw(protocol::encode(c)); }

void TestClient::send_raw(const protocol::Frame& f) {
  if (::send(fd_, f.data(), f.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(f.size())) {
    throw std::runtime_error("send to the cell failed");
  }
}

std::optional<protocol::StatusFrame> TestClient::receive(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::optional<protocol::PathFrame> path;
  for (;;) {
    protocol::Frame f;
    std::size_t got = 0;
    while (got < f.size()) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            deadline - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) return std::nullopt;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
      const ssize_t n = ::recv(fd_, f.data() + got, f.size() - got, 0);
      if (n <= 0) return std::nullopt;
      got += static_cast<std::size_t>(n);
    }
    if (protocol::frame_magic(f) == protocol::path_magic) {
      const auto d = protocol::decode_path(f);
      if (!d.frame) throw std::runtime_error("the cell sent an invalid path frame");
      if (path) throw std::runtime_error("the cell sent two path frames without a status between");
      path = d.frame;
      continue;
    }
    const auto d = protocol::decode_status(f);
    if (!d.frame) throw std::runtime_error("the cell sent an invalid status frame");
    last_path_ = path;
    return d.frame;
  }
}

TestEgmPc::TestEgmPc() {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    throw std::runtime_error("cannot bind the test PC's EGM port");
  }
  socklen_t len = sizeof a;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
}

TestEgmPc::~TestEgmPc() {
  if (fd_ >= 0) ::close(fd_);
}

namespace {

Pose pose_from(const abb::egm::EgmPose& p) {
  return Pose{Vec3(p.pos().x(), p.pos().y(), p.pos().z()),
              Orient{p.orient().u0(), p.orient().u1(), p.orient().u2(), p.orient().u3()}};
}

}  // namespace

std::optional<TestEgmPc::Robot> TestEgmPc::receive(double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout_s * 1000.0)) <= 0) return std::nullopt;
  std::string buf(65536, '\0');
  sockaddr_in from{};
  socklen_t len = sizeof from;
  const ssize_t n =
      ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
  if (n <= 0) return std::nullopt;
  robot_port_ = ntohs(from.sin_port);
  abb::egm::EgmRobot m;
  if (!m.ParseFromArray(buf.data(), static_cast<int>(n))) {
    throw std::runtime_error("the cell sent a datagram that is no EgmRobot");
  }
  Robot r;
  r.seqno = m.header().seqno();
  r.tm_ms = m.header().tm();
  r.feedback = pose_from(m.feedback().cartesian());
  r.planned = pose_from(m.planned().cartesian());
  r.running = m.mcistate().state() == abb::egm::EgmMCIState::MCI_RUNNING;
  r.convergence_met = m.mciconvergencemet();
  return r;
}

void TestEgmPc::answer_raw(const std::string& bytes) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(robot_port_);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
}

void TestEgmPc::answer(const Pose& tcp) {
  abb::egm::EgmSensor m;
  m.mutable_header()->set_seqno(++seqno_);
  m.mutable_header()->set_mtype(abb::egm::EgmHeader::MSGTYPE_CORRECTION);
  auto* c = m.mutable_planned()->mutable_cartesian();
  c->mutable_pos()->set_x(tcp.trans.x());
  c->mutable_pos()->set_y(tcp.trans.y());
  c->mutable_pos()->set_z(tcp.trans.z());
  c->mutable_orient()->set_u0(tcp.rot.q1);
  c->mutable_orient()->set_u1(tcp.rot.q2);
  c->mutable_orient()->set_u2(tcp.rot.q3);
  c->mutable_orient()->set_u3(tcp.rot.q4);
  answer_raw(m.SerializeAsString());
}

CellThread::CellThread(const CellSetup& setup, ClockKind clock, double accept_timeout_s,
                       std::optional<std::uint16_t> egm_pc_port) {
  auto c = Cell::create(setup);
  if (!c.ok()) throw std::runtime_error(c.error().message);
  cell_ = c.take();
  auto s = RobotServer::listen(0);
  if (!s.ok()) throw std::runtime_error(s.error());
  server_ = s.take();
  port_ = server_->port();
  if (egm_pc_port) {
    auto e = EgmEndpoint::open(*egm_pc_port);
    if (!e.ok()) throw std::runtime_error(e.error());
    egm_ = e.take();
  }
  cell_->settle();
  cell_->start(*server_);
  thread_ = std::thread([this, clock, accept_timeout_s] {
    result_ = clock == ClockKind::lockstep
                  ? run_lockstep(*cell_, *server_, accept_timeout_s, egm_.get())
                  : run_realtime(*cell_, *server_, accept_timeout_s, egm_.get());
    server_->close_client();
    cell_->finish();
  });
}

CellThread::~CellThread() {
  if (thread_.joinable()) thread_.join();
}

ClockResult CellThread::join() {
  if (thread_.joinable()) thread_.join();
  return result_;
}

CellSetup make_setup(const SurfaceSpec& surface, const std::string& preset, const TempDir& dir,
                     double duration_s, std::uint64_t seed) {
  CellSetup s;
  s.surface = surface;
  s.tool = shipped_tool();
  s.preset = shipped_preset(preset);
  s.seed = seed;
  s.duration_s = duration_s;
  s.sysfs_dir = dir.file("sysfs");
  s.truth_path = dir.file("truth.csv");
  s.robot_program = source_path("rapid/ContourServer.mod");
  s.log = nullptr;
  return s;
}

std::size_t TruthTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  throw std::runtime_error("no truth column " + name);
}

TruthTable read_truth(const std::string& path) {
  std::ifstream in(path);
  TruthTable t;
  std::string line;
  std::getline(in, line);
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) t.header.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::vector<double> row;
    for (std::string cell; std::getline(r, cell, ',');) row.push_back(std::stod(cell));
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace contourd::cell::test
