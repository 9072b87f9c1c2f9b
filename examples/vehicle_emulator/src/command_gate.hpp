#pragma once
// Which command packets the emulated gateway obeys. Version 2: a core announces its session
// with a hello, which the gateway adopts only while no core is driving (at start, after a
// command timeout or a safe stop). A run or safe-stop command must then carry that session,
// echo the gateway's own session nonce and have a newer sequence; a run command must also
// answer a recent sensor packet, so a recording of an earlier run replayed later is refused.
// Version 1 (insecure): only the sequence rule, reset when no core is driving.

#include <cstdint>

#include "furrow/udp/wire_protocol.hpp"

namespace furrow::emulator {

enum class CommandVerdict : std::uint8_t {
  obey,           ///< Apply it.
  hello,          ///< A core's session announced (adopted or already current); nothing to apply.
  wrong_session,  ///< Not the driving core's session, or not echoing this gateway's.
  stale,          ///< A run command answering a sensor packet older than the freshness window.
  old,            ///< Sequence not newer than the last obeyed (duplicate, replay, reordering).
};

class CommandGate {
 public:
  /// `own_session` 0: version 1. `freshness_packets`: how many sensor packets old the echo of
  /// a run command may be.
  CommandGate(std::uint64_t own_session, std::uint32_t freshness_packets) noexcept
      : own_session_(own_session), freshness_packets_(freshness_packets) {}

  /// `newest_sensor_sequence`: the last sensor packet this gateway sent.
  CommandVerdict classify(const udp::CommandPacket& packet,
                          std::uint32_t newest_sensor_sequence) noexcept;
  /// No core drives any more (command timeout, safe stop): a new one may take over.
  void reopen() noexcept { open_ = true; }

  std::uint64_t own_session() const noexcept { return own_session_; }
  /// The adopted core's session (0: none yet); sensor packets echo it.
  std::uint64_t core_session() const noexcept { return core_session_; }

 private:
  CommandVerdict adopt(const udp::CommandPacket& hello) noexcept;
  bool authenticated() const noexcept { return own_session_ != 0; }

  std::uint64_t own_session_;
  std::uint32_t freshness_packets_;
  std::uint64_t core_session_ = 0;
  bool open_ = true;
  bool has_sequence_ = false;
  std::uint32_t last_sequence_ = 0;
};

}  // namespace furrow::emulator
