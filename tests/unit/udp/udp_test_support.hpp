#pragma once
// Loopback plumbing for the udp driver tests: a fake gateway socket, free ports, and a
// driver configured to talk to it.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <thread>

#include "furrow/udp/authenticated_codec.hpp"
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

/// Writes `key` to a new file of `mode` under the temp directory; returns its path.
inline std::string write_key_file(const LinkKey& key, const std::string& name, mode_t mode = 0600,
                                  std::size_t size = kLinkKeySize) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("furrow-" + name + "-" + std::to_string(::getpid()) + ".key"))
                               .string();
  ::unlink(path.c_str());
  const int descriptor = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (descriptor < 0) throw std::runtime_error("cannot create " + path);
  const std::array<std::uint8_t, 2 * kLinkKeySize> padded = [&] {
    std::array<std::uint8_t, 2 * kLinkKeySize> bytes{};
    for (std::size_t i = 0; i < kLinkKeySize; ++i) bytes[i] = key.data()[i];
    return bytes;
  }();
  const bool written = ::write(descriptor, padded.data(), size) == static_cast<ssize_t>(size);
  ::close(descriptor);
  ::chmod(path.c_str(), mode);
  if (!written) throw std::runtime_error("cannot write " + path);
  return path;
}

/// A v2 gateway: it answers the driver's hello and signs with the link key.
struct KeyedGateway : Gateway {
  LinkKey key = test_key();
  std::uint64_t session = 0x5E55'1011'0000'0001;
  std::uint64_t core_session = 0;  ///< Learnt from the driver's hello.

  /// Signs `packet` with its own session fields as they are (for forgeries and replays).
  std::vector<std::uint8_t> sign(const SensorPacket& packet, const LinkKey& with) const {
    std::vector<std::uint8_t> bytes(kSensorPacketSizeV2);
    const Encoded encoded = encode_v2(packet, with, bytes);
    if (!encoded.ok()) throw std::runtime_error(std::string(encoded.message));
    return bytes;
  }
  /// This gateway's packet: its session, echoing the core's.
  std::vector<std::uint8_t> genuine(SensorPacket packet) const {
    packet.session = session;
    packet.peer_session = core_session;
    return sign(packet, key);
  }
  void send_genuine(const SensorPacket& packet) { send_bytes(genuine(packet)); }

  /// The next command packet, authenticated; status too_short when none came within 1 s.
  Decoded<CommandPacket> receive_keyed_command() {
    std::array<std::uint8_t, kMaxDatagramSize> buffer{};
    Datagram datagram;
    Decoded<CommandPacket> none;
    none.status = CodecStatus::too_short;
    if (!socket.wait_readable(1.0)) return none;
    if (socket.receive(buffer, datagram) != ReceiveOutcome::datagram) return none;
    return decode_command_v2(std::span<const std::uint8_t>(buffer.data(), datagram.size), key);
  }

  /// Waits for the hello, learns the core's session, answers with `first`.
  bool answer_hello(const SensorPacket& first) {
    for (int attempt = 0; attempt < 5; ++attempt) {
      const Decoded<CommandPacket> hello = receive_keyed_command();
      if (hello.ok() && hello.packet.mode == WireCommandMode::hello) {
        core_session = hello.packet.session;
        send_genuine(first);
        return true;
      }
    }
    return false;
  }
};

/// Activates `vehicle` while `gateway` answers its hello with `first` from another thread.
inline runtime::Status activate_keyed(UdpVehicle& vehicle, KeyedGateway& gateway,
                                      const SensorPacket& first) {
  bool answered = false;
  std::thread responder([&] { answered = gateway.answer_hello(first); });
  runtime::Status status = vehicle.activate();
  responder.join();
  if (!answered) return runtime::Status::error("the driver sent no hello");
  return status;
}

}  // namespace furrow::udp::testing
