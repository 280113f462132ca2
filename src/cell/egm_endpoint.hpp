#pragma once
// The robot controller's UdpUc device for EGM, on 127.0.0.1: a UDP socket on a port of its own
// that sends the EgmRobot messages to the PC's port (contourd's robot.egm.port) and takes the
// datagrams that come back. Bytes only: the messages are egm_messages.hpp's. Datagrams from any
// other address or port are not the PC's: counted and dropped. Waiting is bounded by the caller.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "contourd/util/result.hpp"

namespace contourd::cell {

class EgmEndpoint {
 public:
  /// Binds 127.0.0.1 on a free port; the PC is 127.0.0.1:`pc_port`.
  static util::Result<std::unique_ptr<EgmEndpoint>> open(std::uint16_t pc_port);
  ~EgmEndpoint();
  EgmEndpoint(const EgmEndpoint&) = delete;
  EgmEndpoint& operator=(const EgmEndpoint&) = delete;

  std::uint16_t local_port() const { return local_port_; }
  /// Sends one datagram to the PC; false when the kernel refused it (counted; the PC may not be
  /// listening yet: UDP does not care).
  bool send(std::span<const std::byte> bytes);
  /// Waits up to `timeout_s` (0: not at all) for a datagram; true when one is waiting.
  bool wait(double timeout_s);
  /// Takes the next datagram from the PC into `out`; false when none is waiting.
  bool receive(std::vector<std::byte>& out);

  std::uint64_t sent() const { return sent_; }
  std::uint64_t send_failures() const { return send_failures_; }
  std::uint64_t foreign() const { return foreign_; }

 private:
  EgmEndpoint() = default;
  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  std::uint16_t pc_port_ = 0;
  std::uint64_t sent_ = 0;
  std::uint64_t send_failures_ = 0;
  std::uint64_t foreign_ = 0;
};

}  // namespace contourd::cell
