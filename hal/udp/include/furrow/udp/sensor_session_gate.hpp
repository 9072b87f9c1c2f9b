#pragma once
// Wire protocol v2, core side: which authentic sensor packets belong to this run's link. The
// core announces a fresh session nonce (hello); the first packet that echoes it locks the
// gateway's session. From then on a packet must carry that session and echo the core's:
// anything else is a replay of another run or a restarted gateway, and is dropped. A valid
// MAC alone therefore never makes a packet current.

#include <cstdint>

#include "furrow/udp/wire_protocol.hpp"

namespace furrow::udp {

enum class SessionVerdict : std::uint8_t {
  current,      ///< This run's link.
  unconfirmed,  ///< Before the lock: the gateway has not answered the hello yet.
  foreign,      ///< After the lock: another gateway session, or not echoing this run's.
};

class SensorSessionGate {
 public:
  /// Forgets the gateway; `own_session` is the core's nonce for this run.
  void start(std::uint64_t own_session) noexcept {
    own_session_ = own_session;
    gateway_session_ = 0;
    locked_ = false;
  }

  /// Classifies an authentic packet; the first one echoing the core's session locks.
  SessionVerdict classify(const SensorPacket& packet) noexcept {
    if (packet.peer_session != own_session_) {
      return locked_ ? SessionVerdict::foreign : SessionVerdict::unconfirmed;
    }
    if (!locked_) {
      locked_ = true;
      gateway_session_ = packet.session;
      return SessionVerdict::current;
    }
    return packet.session == gateway_session_ ? SessionVerdict::current : SessionVerdict::foreign;
  }

  bool locked() const noexcept { return locked_; }
  std::uint64_t own_session() const noexcept { return own_session_; }
  /// 0 before the lock.
  std::uint64_t gateway_session() const noexcept { return gateway_session_; }

 private:
  std::uint64_t own_session_ = 0;
  std::uint64_t gateway_session_ = 0;
  bool locked_ = false;
};

}  // namespace furrow::udp
