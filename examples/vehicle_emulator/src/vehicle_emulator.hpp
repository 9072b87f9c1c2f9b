#pragma once
// The emulated vehicle gateway: the sim's plant and sensors advanced on the wall clock, sensor
// packets sent to the core at the sensor rate, command packets from the core applied as they
// arrive, and a command timeout that stops the vehicle when the core goes quiet.

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "command_gate.hpp"
#include "command_watchdog.hpp"
#include "emulator_setup.hpp"
#include "furrow/sim/simulated_vehicle.hpp"
#include "furrow/udp/codec.hpp"
#include "furrow/udp/udp_socket.hpp"

namespace furrow::emulator {

struct EmulatorCounters {
  std::uint64_t sensor_sent = 0;
  std::uint64_t sensor_send_failed = 0;
  std::uint64_t command_ok = 0;
  std::uint64_t command_malformed = 0;
  std::uint64_t command_foreign = 0;
  std::uint64_t command_old = 0;          ///< Duplicate or older sequence than the last applied.
  std::uint64_t command_bad_mac = 0;      ///< v2: MAC wrong (forged, another key).
  std::uint64_t command_bad_session = 0;  ///< v2: not the driving core's session.
  std::uint64_t command_stale = 0;        ///< v2: answers a sensor packet too old.
  std::uint64_t command_oversized = 0;
  std::uint64_t command_truncated = 0;
  std::uint64_t hellos = 0;  ///< v2: session announcements.
  std::uint64_t timeouts = 0;
};

class VehicleEmulator {
 public:
  /// Configures the sim, binds the socket, opens the truth log; null with `error` on failure.
  static std::unique_ptr<VehicleEmulator> create(std::unique_ptr<EmulatorSetup> setup,
                                                 std::string& error);
  ~VehicleEmulator();

  /// Runs until the duration ends or `stop` becomes true.
  void run(const std::atomic<bool>& stop);
  const EmulatorCounters& counters() const noexcept { return counters_; }

 private:
  VehicleEmulator(std::unique_ptr<EmulatorSetup> setup, udp::UdpSocket socket);

  /// Sleeps until physics step `step_s`, applying commands the moment they arrive.
  void wait_for_step(std::int64_t start_ns, double step_s, runtime::Measurement& scratch,
                     const std::atomic<bool>& stop) noexcept;
  void poll_commands(double now_s) noexcept;
  void receive_command(std::span<const std::uint8_t> bytes, const udp::Datagram& datagram,
                       double now_s) noexcept;
  void count_fault(udp::CodecStatus status, const udp::Datagram& datagram) noexcept;
  void apply(const udp::CommandPacket& packet, double now_s) noexcept;
  void stop_vehicle() noexcept;
  void send_sensor_packet(const runtime::Measurement& measurement) noexcept;
  void write_truth_row(double now_s) noexcept;
  void log(double now_s, const char* text) const noexcept;
  void print_counters() const noexcept;

  std::unique_ptr<EmulatorSetup> setup_;
  udp::UdpSocket socket_;
  sim::SimulatedVehicle vehicle_;
  CommandWatchdog watchdog_;
  EmulatorCounters counters_;
  std::FILE* truth_log_ = nullptr;

  std::array<std::uint8_t, udp::kMaxDatagramSize> receive_buffer_{};
  std::array<std::uint8_t, udp::kSensorPacketSizeV2> send_buffer_{};
  CommandGate gate_;
  std::uint32_t sensor_sequence_ = 0;
  runtime::Command applied_{};  ///< What the actuators were last told (after a stop: the stop).
  bool core_safe_stop_ = false;
};

}  // namespace furrow::emulator
