#pragma once
// Loopback plumbing for the udp driver tests: a fake gateway socket, free ports, and a
// driver configured to talk to it.

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "furrow/udp/codec.hpp"
#include "furrow/udp/udp_socket.hpp"
#include "furrow/udp/udp_vehicle.hpp"
#include "packet_builders.hpp"

namespace furrow::udp::testing {

inline constexpr std::uint32_t kLoopback = 0x7F000001;

inline UdpSocket open_loopback_socket() {
  SocketOpenResult opened = UdpSocket::open({kLoopback, 0});
  if (!opened.socket) throw std::runtime_error(opened.error);
  return std::move(*opened.socket);
}

/// A port that was free a moment ago (the kernel's choice for port 0).
inline std::uint16_t free_port() {
  return open_loopback_socket().local_endpoint().port;
}

/// Loopback delivery is immediate, but let the kernel finish queueing before a read.
inline void settle() {
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

struct Gateway {
  UdpSocket socket = open_loopback_socket();
  Ipv4Endpoint driver{};

  std::uint16_t port() const { return socket.local_endpoint().port; }

  void send_bytes(std::span<const std::uint8_t> bytes) {
    ASSERT_TRUE(socket.send_to(bytes, driver));
  }
  void send(const SensorPacket& packet) {
    std::array<std::uint8_t, kMaxDatagramSize> buffer{};
    const Encoded encoded = encode(packet, buffer);
    ASSERT_TRUE(encoded.ok()) << encoded.message;
    send_bytes(std::span<const std::uint8_t>(buffer.data(), encoded.size));
  }
  /// The next command packet the driver sent, waiting up to 1 s.
  Decoded<CommandPacket> receive_command() {
    std::array<std::uint8_t, kMaxDatagramSize> buffer{};
    Datagram datagram;
    Decoded<CommandPacket> none;
    none.status = CodecStatus::too_short;
    if (!socket.wait_readable(1.0)) return none;
    if (socket.receive(buffer, datagram) != ReceiveOutcome::datagram) return none;
    return decode_command(std::span<const std::uint8_t>(buffer.data(), datagram.size));
  }
};

inline runtime::ParameterSet driver_parameters(std::uint16_t bind_port, std::uint16_t peer_port) {
  runtime::ParameterSet parameters;
  parameters.set("bind_address", std::string("127.0.0.1"));
  parameters.set("bind_port", std::int64_t{bind_port});
  parameters.set("peer_address", std::string("127.0.0.1"));
  parameters.set("peer_port", std::int64_t{peer_port});
  parameters.set("startup_timeout_s", 1.0);
  parameters.set("stale_after_s", 0.5);
  parameters.set("insecure", true);  // v1: the authenticated link has its own fixture
  return parameters;
}

inline runtime::PluginContext hardware_context() {
  runtime::PluginContext context;
  context.instance_name = "hardware";
  return context;
}

inline std::uint64_t seconds_ns(double seconds) {
  return static_cast<std::uint64_t>(seconds * 1e9);
}

}  // namespace furrow::udp::testing
