#include "command_gate.hpp"

namespace furrow::emulator {

CommandVerdict CommandGate::adopt(const udp::CommandPacket& hello) noexcept {
  if (core_session_ != 0 && hello.session == core_session_) return CommandVerdict::hello;
  if (!open_) return CommandVerdict::wrong_session;  // another core is driving
  core_session_ = hello.session;
  has_sequence_ = false;  // the new core counts its own sequence
  return CommandVerdict::hello;
}

CommandVerdict CommandGate::classify(const udp::CommandPacket& packet,
                                     std::uint32_t newest_sensor_sequence) noexcept {
  if (packet.mode == udp::WireCommandMode::hello) return adopt(packet);
  if (authenticated()) {
    if (core_session_ == 0 || packet.session != core_session_ ||
        packet.peer_session != own_session_) {
      return CommandVerdict::wrong_session;
    }
  } else if (open_) {
    has_sequence_ = false;  // v1: a restarted core counts from 1 again
  }
  const auto ahead = static_cast<std::int32_t>(packet.sequence - last_sequence_);
  if (has_sequence_ && ahead <= 0) return CommandVerdict::old;
  // A safe stop of the driving core is obeyed whatever it answers: stopping is always safe.
  if (authenticated() && packet.mode == udp::WireCommandMode::run &&
      newest_sensor_sequence - packet.sensor_sequence_echo > freshness_packets_) {
    return CommandVerdict::stale;
  }
  has_sequence_ = true;
  last_sequence_ = packet.sequence;
  open_ = false;
  return CommandVerdict::obey;
}

}  // namespace furrow::emulator
