#pragma once
// The "udp" hardware: the real vehicle behind its gateway. read() drains the socket, keeps the
// newest authentic sensor packet of this run's session from the configured peer and counts
// everything it drops; write() sends the command packet. Neither allocates (the MAC is
// computed into fixed buffers).

#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "furrow/runtime/plugin.hpp"
#include "furrow/udp/codec.hpp"
#include "furrow/udp/datagram_fault.hpp"
#include "furrow/udp/sensor_packet_filter.hpp"
#include "furrow/udp/sensor_session_gate.hpp"
#include "furrow/udp/udp_settings.hpp"
#include "furrow/udp/udp_socket.hpp"

namespace furrow::udp {

/// What read() and write() have seen since activate(); exposed as diagnostics columns.
struct LinkCounters {
  std::uint64_t rx_ok = 0;              ///< Sensor packets accepted (newest at their arrival).
  std::uint64_t rx_malformed = 0;       ///< From the peer, not decodable (counted below excluded).
  std::uint64_t rx_bad_crc = 0;         ///< From the peer, CRC trailer wrong (v1).
  std::uint64_t rx_foreign = 0;         ///< From any other address or port.
  std::uint64_t rx_duplicate = 0;       ///< Sequence already seen.
  std::uint64_t rx_out_of_order = 0;    ///< Older sequence arriving late.
  std::uint64_t rx_stale = 0;           ///< Timestamp too far behind the newest.
  std::uint64_t tx_ok = 0;              ///< Command packets sent.
  std::uint64_t tx_failed = 0;          ///< Command packets the kernel refused.
  std::uint64_t rx_bad_mac = 0;         ///< From the peer's address, MAC wrong (v2): forged.
  std::uint64_t rx_bad_session = 0;     ///< Authentic, but not this run's session (v2): replay.
  std::uint64_t rx_oversized = 0;       ///< Larger than a sensor packet (or the buffer).
  std::uint64_t rx_truncated = 0;       ///< Shorter than a sensor packet.
  std::uint64_t rx_kernel_dropped = 0;  ///< Dropped by the kernel, receive queue full.
  /// Why the last datagram from the peer was rejected by the decoder (ok: none yet).
  CodecStatus last_reject = CodecStatus::ok;
};

class UdpVehicle final : public runtime::Hardware {
 public:
  static runtime::ParameterSchema schema() { return udp_parameter_schema(); }
  /// udp_settings_issues, and a bind_address that is not an address of this machine (tried
  /// on port 0, so a running vehicle's port stays free).
  static std::vector<runtime::ParameterIssue> validate(const runtime::ParameterSet& parameters,
                                                       const runtime::PluginContext& context);

  /// Validates the parameters and binds the socket.
  runtime::Status configure(const runtime::ParameterSet& parameters,
                            const runtime::PluginContext& context) override;
  /// Resets the counters and waits up to startup_timeout_s for a valid sensor packet; returns
  /// half a control period after its arrival.
  runtime::Status activate() override;
  /// Sends a safe stop (hydrostat 0, steering held at the last command).
  void deactivate() noexcept override;
  void cleanup() noexcept override;

  std::vector<std::string> diagnostic_names() const override;
  void diagnostics(std::span<double> values) const noexcept override;

  runtime::TickStatus read(double time_s, runtime::Measurement& measurement) noexcept override;
  runtime::TickStatus write(const runtime::Command& command) noexcept override;

  const LinkCounters& counters() const noexcept { return counters_; }
  /// The socket's local endpoint (its actual port), for tests; {} before configure.
  Ipv4Endpoint local_endpoint() const noexcept;

 private:
  /// Reads every queued datagram; true when a newer sensor packet was accepted.
  bool drain() noexcept;
  void handle(std::span<const std::uint8_t> bytes, const Datagram& datagram) noexcept;
  void count_fault(CodecStatus status, const Datagram& datagram) noexcept;
  /// v2: false (and counted) when an authentic packet is not of this run's session.
  bool in_session(const SensorPacket& packet) noexcept;
  void accept(const SensorPacket& packet, const Datagram& datagram) noexcept;
  /// v2: announces this run's session until the gateway echoes it.
  void send_hello() noexcept;
  std::string startup_failure() const;
  void report_rejections() const noexcept;
  double latest_age_s() const noexcept;
  void fill(runtime::Measurement& measurement, double time_s) const noexcept;
  runtime::TickStatus send(const runtime::Command& command) noexcept;

  std::optional<UdpSettings> settings_;
  std::string instance_name_;
  double period_s_ = 0.2;
  const std::atomic<bool>* stop_requested_ = nullptr;
  std::optional<UdpSocket> socket_;
  SensorPacketFilter filter_;
  LinkCounters counters_;
  std::array<std::uint8_t, kMaxDatagramSize> receive_buffer_{};
  std::array<std::uint8_t, kCommandPacketSizeV2> send_buffer_{};
  SensorSessionGate gate_;
  std::uint64_t startup_unanswered_ = 0;  ///< v2: authentic packets before the gateway's echo.
  std::uint64_t kernel_drops_at_activate_ = 0;
  std::uint64_t kernel_drops_seen_ = 0;

  std::optional<SensorPacket> latest_;
  std::int64_t latest_arrival_realtime_ns_ = 0;
  bool unread_packet_ = false;  ///< latest_ has not been returned by read() yet.
  std::uint32_t used_sensor_sequence_ = 0;
  std::uint32_t command_sequence_ = 0;
  runtime::Command last_command_{};
};

}  // namespace furrow::udp
