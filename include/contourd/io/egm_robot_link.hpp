#pragma once
// The robot link over ABB's Externally Guided Motion (RobotWare option 689-1): the controller's
// UdpUc device sends an EgmRobot every \SampleRate ms (4) to robot.egm.port on this PC; each
// send() answers with one EgmSensor carrying the next planned pose, to the address and port the
// session's first EgmRobot came from. Wire format: protocol/egm.hpp (hand codec, no heap). EGM
// has no authentication: what this link checks only keeps a careless or hostile neighbour from
// passing for the robot within a session, it does not replace a network of the robot's own.
//
// - A "session" (LinkState::connected) begins with the second of two valid EgmRobot from
//   robot.host, the same port, newer, within robot.egm.timeout_s and standing where the first
//   said (a single datagram starts nothing: unconfirmed_starts), and ends when none has come for
//   robot.egm.timeout_s; it is pinned to that address and port (datagrams from another port count
//   as foreign and get no answer until the session ends). A session starts from the robot's own
//   state, its measured pose (feedBack.cartesian), and only when EGM's planned pose is within
//   robot.egm.max_tracking_error_mm of it (else: refused_starts, the reason in last_error(),
//   nothing streamed).
// - The planned pose is the fixed tool's (EGMActPose \Tool, its TCP at L_mid): each command's
//   step is applied on the PC by an EgmTargetModel (the socket module's RelTool, with the TCP
//   offset dz), a STOP holds the robot where its feedback says it is, a frame without MOTION
//   repeats the planned pose. While the robot's condition is tracking_lost (its measured pose
//   beyond max_tracking_error_mm from the planned one), in any state of the daemon, every answer
//   holds it where it stands.
// - latest_status() presents the newest EgmRobot as a status frame: the measured pose (feedBack,
//   orientation as Euler ZYX), the controller's time stamp as clock_ms, and, since EGM takes
//   every reference at once and acknowledges none, seq = the last command sent. An EgmRobot
//   whose seqno is not newer than the newest (a duplicate, a replay) is no status and no sync
//   (seq_echoes).
// - Datagrams from any other address, and datagrams that are no EgmRobot DATA message with a
//   header and a measured pose, are counted (foreign_datagrams, bad_datagrams) and otherwise
//   ignored; last_error() says why the last session ended while one is pending, else names the
//   last datagram ignored; seqno gaps are counted in messages_lost.
// Every call is bounded, non-blocking but for wait_status()'s ppoll(), and allocation-free after
// open().
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "contourd/io/robot_link.hpp"
#include "contourd/protocol/egm.hpp"
#include "contourd/util/result.hpp"

namespace contourd::io {

/// `robot.egm.*` in config/contourd.yaml (the host is robot.host).
struct EgmLinkOptions {
  std::string host = "192.168.125.1";  ///< the controller: other senders are not the robot
  std::uint16_t port = protocol::egm::default_port;  ///< UDP port contourd listens on
  /// The local address it listens on: "" = the one the kernel routes robot.host through (the
  /// robot's network only), else a numeric address ("0.0.0.0": every interface).
  std::string listen_address;
  double timeout_s = 0.1;               ///< no EgmRobot for this long ends a session
  std::uint32_t max_seqno_gap = 5;      ///< a seqno jump beyond this (4 lost) is messages_lost
  double max_tracking_error_mm = 50.0;  ///< measured pose this far from the reference:
                                        ///< tracking_lost
  bool operator==(const EgmLinkOptions&) const = default;
};

/// A pose as EGM carries it: base frame (the correction frame), mm, unit quaternion.
struct EgmPose {
  protocol::egm::Cartesian pos;
  protocol::egm::Quaternion orient;
};

/// The pose arithmetic the link needs, supplied from outside io (the daemon's conventions).
class EgmTargetModel {
 public:
  virtual ~EgmTargetModel() = default;
  /// The fixed tool's pose after one command's step (ddx, ddy, ddz, dtheta_x, dtheta_y in the
  /// tool frame about the pivot dz beyond the fixed TCP).
  virtual EgmPose step(const EgmPose& planned, const protocol::CommandFrame& command) const = 0;
  /// An orientation as status frames give it: Euler ZYX in degrees, {ez, ey, ex}.
  virtual std::array<double, 3> euler_zyx_deg(const protocol::egm::Quaternion& q) const = 0;
};

class EgmRobotLink final : public RobotLink {
 public:
  /// Resolves options.host once (numeric, or a name looked up now, IPv4 preferred) and binds a
  /// UDP socket to options.port on every address of its family. `model` must outlive the link.
  /// Fails with a message naming the robot.* key (bad host, port in use, ...).
  static util::Result<std::unique_ptr<EgmRobotLink>> open(const EgmLinkOptions& options,
                                                          const EgmTargetModel& model);
  ~EgmRobotLink() override;
  EgmRobotLink(const EgmRobotLink&) = delete;
  EgmRobotLink& operator=(const EgmRobotLink&) = delete;

  /// Reads every datagram waiting (at most a bounded number per call) and ends a session that
  /// has been silent for timeout_s.
  void poll(util::Nanos now_ns) override;
  /// True at once if an EgmRobot arrived since the last call that returned true; otherwise
  /// waits in ppoll() for one until deadline_ns. Messages are stamped with the kernel's receive
  /// time.
  bool wait_status(util::Nanos deadline_ns) override;
  /// Applies the frame to the planned pose and sends the EgmSensor. not_connected outside a
  /// session; would_block when the socket refuses it (counted in send_failures).
  SendStatus send(protocol::CommandFrame frame) override;
  LinkState state() const override;
  const StatusEvent& latest_status() const override;
  const LinkStats& stats() const override;
  const char* last_error() const override;
  RobotCondition condition() const override;

  /// The planned pose the last send() sent (or the session's start).
  const EgmPose& planned() const;
  /// The local UDP port (options.port, or the one the kernel chose for 0).
  std::uint16_t local_port() const;

 private:
  struct Impl;
  explicit EgmRobotLink(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace contourd::io
