#include "furrow/udp/udp_vehicle.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>

namespace furrow::udp {

using runtime::Command;
using runtime::CommandMode;
using runtime::Measurement;
using runtime::Status;
using runtime::TickStatus;

namespace {
/// Bounds one read(): a flood of datagrams cannot keep the tick in the drain loop.
constexpr int kMaxDatagramsPerDrain = 4096;
constexpr double kStopPollS = 0.05;

bool fix_at_least(FixQuality fix, FixQuality minimum) noexcept {
  return static_cast<std::uint8_t>(fix) >= static_cast<std::uint8_t>(minimum);
}
}  // namespace

Status UdpVehicle::configure(const runtime::ParameterSet& parameters,
                             const runtime::PluginContext& context) {
  settings_.reset();
  socket_.reset();
  instance_name_ = context.instance_name.empty() ? "hardware" : context.instance_name;
  period_s_ = context.period_s;
  stop_requested_ = context.stop_requested;
  UdpSettings settings;
  if (Status status = read_udp_settings(parameters, instance_name_, settings); !status) {
    return status;
  }
  SocketOpenResult opened = UdpSocket::open(settings.bind);
  if (!opened.socket) {
    // An address that is not this machine's is the address's fault, anything else the port's.
    const char* key = opened.error_number == EADDRNOTAVAIL ? "bind_address" : "bind_port";
    return Status::error(instance_name_ + "." + key + ": " + opened.error);
  }
  socket_ = std::move(opened.socket);
  filter_ =
      SensorPacketFilter(static_cast<std::int64_t>(std::llround(settings.stale_after_s * 1e9)));
  settings_ = settings;
  return Status::ok();
}

Status UdpVehicle::activate() {
  if (!settings_ || !socket_) return Status::error("activate() before a successful configure()");
  counters_ = {};
  filter_.reset();
  latest_.reset();
  unread_packet_ = false;
  last_command_ = {};
  const std::int64_t deadline_ns =
      monotonic_ns() + static_cast<std::int64_t>(std::llround(settings_->startup_timeout_s * 1e9));
  while (true) {
    // Only a packet that arrived within stale_after_s counts: an old queue is not a live link.
    if (drain() && latest_age_s() <= settings_->stale_after_s) {
      // The loop's first tick follows soon after activate(). Returning half a period after
      // the packet puts the ticks midway between the packets of a gateway that sends at the
      // control rate, instead of just behind them, where any jitter moves a packet into the
      // next tick.
      const double wait_s = 0.5 * period_s_ - latest_age_s();
      if (wait_s > 0.0) {
        std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
      }
      return Status::ok();
    }
    if (stop_requested_ != nullptr && stop_requested_->load()) {
      return Status::error(instance_name_ +
                           ": interrupted while waiting for the first sensor "
                           "packet from " +
                           settings_->peer.to_string());
    }
    const std::int64_t left_ns = deadline_ns - monotonic_ns();
    if (left_ns <= 0) break;
    // A signal interrupts the wait; the cap bounds the reaction if it lands just before it.
    socket_->wait_readable(std::min(static_cast<double>(left_ns) * 1e-9, kStopPollS));
  }
  auto count = [](std::uint64_t value) { return std::to_string(value); };
  return Status::error(
      instance_name_ + ": no valid sensor packet from " + settings_->peer.to_string() + " within " +
      runtime::to_toml_text(settings_->startup_timeout_s) + " s (startup_timeout_s) on " +
      socket_->local_endpoint().to_string() + "; received " + count(counters_.rx_ok) + " ok, " +
      count(counters_.rx_malformed) + " malformed, " + count(counters_.rx_bad_crc) +
      " with a bad CRC, " + count(counters_.rx_foreign) + " from other senders, " +
      count(counters_.rx_stale) + " stale");
}

void UdpVehicle::deactivate() noexcept {
  if (!socket_ || !settings_) return;
  Command stop = last_command_;
  stop.input(model::input::hp) = 0.0;
  if (!stop.input.allFinite()) stop.input.setZero();
  stop.mode = CommandMode::safe_stop;
  (void)send(stop);
}

void UdpVehicle::cleanup() noexcept {
  socket_.reset();
  settings_.reset();
}

Ipv4Endpoint UdpVehicle::local_endpoint() const noexcept {
  return socket_ ? socket_->local_endpoint() : Ipv4Endpoint{};
}

std::vector<std::string> UdpVehicle::diagnostic_names() const {
  return {"rx_ok",        "rx_malformed",    "rx_bad_crc",      "rx_foreign",
          "rx_duplicate", "rx_out_of_order", "rx_stale",        "tx_ok",
          "tx_failed",    "rx_last_reject",  "sensor_sequence", "packet_age_s"};
}

void UdpVehicle::diagnostics(std::span<double> values) const noexcept {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double all[] = {static_cast<double>(counters_.rx_ok),
                        static_cast<double>(counters_.rx_malformed),
                        static_cast<double>(counters_.rx_bad_crc),
                        static_cast<double>(counters_.rx_foreign),
                        static_cast<double>(counters_.rx_duplicate),
                        static_cast<double>(counters_.rx_out_of_order),
                        static_cast<double>(counters_.rx_stale),
                        static_cast<double>(counters_.tx_ok),
                        static_cast<double>(counters_.tx_failed),
                        static_cast<double>(counters_.last_reject),
                        latest_ ? static_cast<double>(latest_->sequence) : nan,
                        latest_ ? latest_age_s() : nan};
  for (std::size_t j = 0; j < values.size() && j < std::size(all); ++j) values[j] = all[j];
}

void UdpVehicle::handle(std::span<const std::uint8_t> bytes, const Datagram& datagram) noexcept {
  if (datagram.from != settings_->peer) {
    ++counters_.rx_foreign;
    return;
  }
  if (datagram.truncated) {
    ++counters_.rx_malformed;
    counters_.last_reject = CodecStatus::bad_length;
    return;
  }
  const Decoded<SensorPacket> decoded = decode_sensor(bytes);
  if (!decoded.ok()) {
    ++(decoded.status == CodecStatus::bad_crc ? counters_.rx_bad_crc : counters_.rx_malformed);
    counters_.last_reject = decoded.status;
    return;
  }
  switch (filter_.classify(decoded.packet.sequence, decoded.packet.timestamp_ns)) {
    case PacketVerdict::accepted:
      ++counters_.rx_ok;
      latest_ = decoded.packet;
      latest_arrival_realtime_ns_ = datagram.arrival_realtime_ns;
      unread_packet_ = true;
      break;
    case PacketVerdict::duplicate:
      ++counters_.rx_duplicate;
      break;
    case PacketVerdict::out_of_order:
      ++counters_.rx_out_of_order;
      break;
    case PacketVerdict::stale:
      ++counters_.rx_stale;
      break;
  }
}

bool UdpVehicle::drain() noexcept {
  bool accepted = false;
  for (int i = 0; i < kMaxDatagramsPerDrain; ++i) {
    Datagram datagram;
    const ReceiveOutcome outcome = socket_->receive(receive_buffer_, datagram);
    if (outcome != ReceiveOutcome::datagram) break;
    const std::uint64_t ok_before = counters_.rx_ok;
    handle(std::span<const std::uint8_t>(receive_buffer_.data(), datagram.size), datagram);
    accepted = accepted || counters_.rx_ok != ok_before;
  }
  return accepted;
}

double UdpVehicle::latest_age_s() const noexcept {
  // Arrival stamp and now on the same clock; a clock step backwards reads as age 0.
  const std::int64_t age_ns = realtime_ns() - latest_arrival_realtime_ns_;
  return age_ns > 0 ? static_cast<double>(age_ns) * 1e-9 : 0.0;
}

void UdpVehicle::fill(Measurement& measurement, double time_s) const noexcept {
  namespace out = model::output;
  measurement.time_s = time_s;
  for (int j = 0; j < model::kOutputSize; ++j) {
    measurement.values(j) = latest_->outputs[j];
    measurement.valid[j] = latest_->valid(j);
  }
  const bool tractor_fix = fix_at_least(latest_->tractor_fix, settings_->minimum_fix);
  const bool trailer_fix = fix_at_least(latest_->trailer_fix, settings_->minimum_fix);
  measurement.valid[out::xt] = measurement.valid[out::xt] && tractor_fix;
  measurement.valid[out::yt] = measurement.valid[out::yt] && tractor_fix;
  measurement.valid[out::xi] = measurement.valid[out::xi] && trailer_fix;
  measurement.valid[out::yi] = measurement.valid[out::yi] && trailer_fix;
}

TickStatus UdpVehicle::read(double time_s, Measurement& measurement) noexcept {
  if (!settings_ || !socket_) return TickStatus::failed("udp not configured");
  drain();
  measurement.time_s = time_s;
  if (!latest_) {
    measurement.valid.fill(false);
    return TickStatus::failed("no sensor packet received");
  }
  if (latest_age_s() > settings_->stale_after_s) {
    measurement.valid.fill(false);
    return TickStatus::failed("sensor data stale: no packet within stale_after_s");
  }
  fill(measurement, time_s);
  if (!unread_packet_) {
    // The values are those already delivered; nothing is newly measured.
    measurement.valid.fill(false);
    return TickStatus::degraded("no new sensor packet since the last tick");
  }
  unread_packet_ = false;
  used_sensor_sequence_ = latest_->sequence;
  return TickStatus::ok();
}

TickStatus UdpVehicle::send(const Command& command) noexcept {
  CommandPacket packet;
  packet.sequence = ++command_sequence_;
  packet.timestamp_ns = static_cast<std::uint64_t>(monotonic_ns());
  packet.delta_t_rad = command.input(model::input::delta_t);
  packet.delta_i_rad = command.input(model::input::delta_i);
  packet.hp_pct = command.input(model::input::hp);
  packet.mode =
      command.mode == CommandMode::safe_stop ? WireCommandMode::safe_stop : WireCommandMode::run;
  packet.sensor_sequence_echo = used_sensor_sequence_;
  const Encoded encoded = encode(packet, send_buffer_);
  if (!encoded.ok()) return TickStatus::failed("command not encodable");
  if (!socket_->send_to(std::span<const std::uint8_t>(send_buffer_.data(), encoded.size),
                        settings_->peer)) {
    ++counters_.tx_failed;
    return TickStatus::failed("command send failed");
  }
  ++counters_.tx_ok;
  last_command_ = command;
  return TickStatus::ok();
}

TickStatus UdpVehicle::write(const Command& command) noexcept {
  if (!settings_ || !socket_) return TickStatus::failed("udp not configured");
  if (!command.input.allFinite()) return TickStatus::failed("non-finite command");
  return send(command);
}

}  // namespace furrow::udp
