#pragma once
// A non-blocking IPv4 UDP socket: bound at open, then receive/send without allocating. The
// kernel stamps each datagram's arrival (SO_TIMESTAMPNS), so a packet's age is known even
// when it was read from the queue much later.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace furrow::udp {

struct Ipv4Endpoint {
  std::uint32_t address = 0;  ///< Host byte order.
  std::uint16_t port = 0;

  bool operator==(const Ipv4Endpoint&) const = default;
  /// "a.b.c.d:port".
  std::string to_string() const;
};

/// Dotted-quad IPv4 text ("127.0.0.1") in host byte order; nullopt for anything else.
std::optional<std::uint32_t> parse_ipv4(std::string_view text);

/// One datagram as received.
struct Datagram {
  std::size_t size = 0;    ///< Bytes in the buffer.
  bool truncated = false;  ///< The datagram was larger than the buffer.
  Ipv4Endpoint from{};
  std::int64_t arrival_realtime_ns = 0;  ///< Kernel arrival stamp (CLOCK_REALTIME).
  /// Datagrams the kernel dropped on this socket (queue full) since it opened, as of this one's
  /// arrival (SO_RXQ_OVFL); 0 when none were dropped.
  std::uint32_t kernel_drops_total = 0;
};

enum class ReceiveOutcome { datagram, empty, error };

struct SocketOpenResult;

class UdpSocket {
 public:
  /// A non-blocking socket bound to `local` (port 0: any free port).
  static SocketOpenResult open(const Ipv4Endpoint& local);

  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket();

  /// Takes the next queued datagram, if any.
  ReceiveOutcome receive(std::span<std::uint8_t> buffer, Datagram& datagram) noexcept;
  /// Sends one datagram; false (errno kept) when the kernel refused it.
  bool send_to(std::span<const std::uint8_t> bytes, const Ipv4Endpoint& to) noexcept;
  /// Waits until a datagram is queued or `timeout_s` passed; true when one is queued.
  bool wait_readable(double timeout_s) noexcept;
  /// The bound address and port (the actual port when bound to port 0).
  Ipv4Endpoint local_endpoint() const noexcept;

 private:
  explicit UdpSocket(int descriptor) noexcept : descriptor_(descriptor) {}
  int descriptor_ = -1;
};

struct SocketOpenResult {
  std::optional<UdpSocket> socket;
  int error_number = 0;  ///< errno of the call that failed.
  std::string error;     ///< "cannot bind 127.0.0.1:47001: Address already in use".
};

/// CLOCK_MONOTONIC and CLOCK_REALTIME in ns.
std::int64_t monotonic_ns() noexcept;
std::int64_t realtime_ns() noexcept;

}  // namespace furrow::udp
