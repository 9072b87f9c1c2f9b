#include "furrow/udp/udp_vehicle.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <thread>

#include "furrow/udp/link_codec.hpp"

namespace furrow::udp {

using runtime::Command;
using runtime::CommandMode;
using runtime::Measurement;
using runtime::Status;
using runtime::TickStatus;

namespace {
/// Bounds one read(): a flood of datagrams cannot keep the tick in the drain loop.
constexpr int kMaxDatagramsPerDrain = 4096;
/// How often activate() repeats its hello while the gateway has not answered.
constexpr double kHelloInterval_s = 0.1;
constexpr double kStopPollS = 0.05;

bool fix_at_least(FixQuality fix, FixQuality minimum) noexcept {
  return static_cast<std::uint8_t>(fix) >= static_cast<std::uint8_t>(minimum);
}
}  // namespace

std::vector<runtime::ParameterIssue> UdpVehicle::validate(const runtime::ParameterSet& parameters,
                                                          const runtime::PluginContext& context) {
  UdpSettings settings;
  std::vector<runtime::ParameterIssue> issues =
      udp_settings_issues(parameters, context.config_directory, settings);
  const bool address_read = std::none_of(
      issues.begin(), issues.end(), [](const auto& issue) { return issue.key == "bind_address"; });
  if (address_read) {
    const SocketOpenResult probe = UdpSocket::open(Ipv4Endpoint{settings.bind.address, 0});
    if (!probe.socket && probe.error_number == EADDRNOTAVAIL) {
      issues.push_back({"bind_address", probe.error + " (not an address of this machine)"});
    }
  }
  return issues;
}

Status UdpVehicle::configure(const runtime::ParameterSet& parameters,
                             const runtime::PluginContext& context) {
  settings_.reset();
  socket_.reset();
  instance_name_ = context.instance_name.empty() ? "hardware" : context.instance_name;
  period_s_ = context.period_s;
  stop_requested_ = context.stop_requested;
  UdpSettings settings;
  if (Status status =
          read_udp_settings(parameters, instance_name_, context.config_directory, settings);
      !status) {
    return status;
  }
  if (settings.security.insecure()) {
    std::fprintf(stderr, "%s\n", insecure_link_warning(instance_name_).c_str());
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
  startup_unanswered_ = 0;
  kernel_drops_at_activate_ = kernel_drops_seen_;
  gate_.start(settings_->security.insecure() ? 0 : new_session_nonce());
  const std::int64_t deadline_ns =
      monotonic_ns() + static_cast<std::int64_t>(std::llround(settings_->startup_timeout_s * 1e9));
  std::int64_t next_hello_ns = monotonic_ns();
  while (true) {
    if (!settings_->security.insecure() && monotonic_ns() >= next_hello_ns) {
      send_hello();
      next_hello_ns += static_cast<std::int64_t>(kHelloInterval_s * 1e9);
    }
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
    const std::int64_t now_ns = monotonic_ns();
    if (now_ns >= deadline_ns) break;
    const std::int64_t until_ns = settings_->security.insecure()
                                      ? deadline_ns
                                      : std::min(deadline_ns, std::max(next_hello_ns, now_ns));
    // A signal interrupts the wait; the cap bounds the reaction if it lands just before it.
    socket_->wait_readable(std::min(static_cast<double>(until_ns - now_ns) * 1e-9, kStopPollS));
  }
  return Status::error(startup_failure());
}

std::string UdpVehicle::startup_failure() const {
  auto count = [](std::uint64_t value) { return std::to_string(value); };
  std::string text =
      instance_name_ + ": no valid sensor packet from " + settings_->peer.to_string() + " within " +
      runtime::to_toml_text(settings_->startup_timeout_s) + " s (startup_timeout_s) on " +
      socket_->local_endpoint().to_string() + "; received " + count(counters_.rx_ok) + " ok, " +
      count(counters_.rx_malformed) + " malformed, " +
      count(counters_.rx_oversized + counters_.rx_truncated) + " of the wrong size, " +
      count(counters_.rx_foreign) + " from other senders, " + count(counters_.rx_stale) + " stale";
  if (settings_->security.insecure()) {
    return text + ", " + count(counters_.rx_bad_crc) + " with a bad CRC";
  }
  return text + ", " + count(counters_.rx_bad_mac) + " with a bad MAC (another key, or forged), " +
         count(startup_unanswered_) +
         " authentic but not answering this run's hello (is another core driving the gateway?)";
}

void UdpVehicle::deactivate() noexcept {
  if (!socket_ || !settings_) return;
  Command stop = last_command_;
  stop.input(model::input::hp) = 0.0;
  if (!stop.input.allFinite()) stop.input.setZero();
  stop.mode = CommandMode::safe_stop;
  (void)send(stop);
  report_rejections();
}

void UdpVehicle::report_rejections() const noexcept {
  const LinkCounters& c = counters_;
  const std::uint64_t dropped = c.rx_malformed + c.rx_bad_crc + c.rx_bad_mac + c.rx_bad_session +
                                c.rx_oversized + c.rx_truncated + c.rx_duplicate +
                                c.rx_kernel_dropped;
  if (dropped == 0) return;
  std::fprintf(stderr,
               "%s: link dropped %llu datagrams from the gateway's address: %llu bad MAC, %llu "
               "other session, %llu duplicate, %llu oversized, %llu truncated, %llu malformed, "
               "%llu bad CRC, %llu by the kernel (queue full)\n",
               instance_name_.c_str(), static_cast<unsigned long long>(dropped),
               static_cast<unsigned long long>(c.rx_bad_mac),
               static_cast<unsigned long long>(c.rx_bad_session),
               static_cast<unsigned long long>(c.rx_duplicate),
               static_cast<unsigned long long>(c.rx_oversized),
               static_cast<unsigned long long>(c.rx_truncated),
               static_cast<unsigned long long>(c.rx_malformed),
               static_cast<unsigned long long>(c.rx_bad_crc),
               static_cast<unsigned long long>(c.rx_kernel_dropped));
}

void UdpVehicle::cleanup() noexcept {
  socket_.reset();
  settings_.reset();
}

Ipv4Endpoint UdpVehicle::local_endpoint() const noexcept {
  return socket_ ? socket_->local_endpoint() : Ipv4Endpoint{};
}

std::vector<std::string> UdpVehicle::diagnostic_names() const {
  return {"rx_ok",           "rx_malformed",     "rx_bad_crc", "rx_foreign",     "rx_duplicate",
          "rx_out_of_order", "rx_stale",         "tx_ok",      "tx_failed",      "rx_last_reject",
          "sensor_sequence", "packet_age_s",     "rx_bad_mac", "rx_bad_session", "rx_oversized",
          "rx_truncated",    "rx_kernel_dropped"};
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
                        latest_ ? latest_age_s() : nan,
                        static_cast<double>(counters_.rx_bad_mac),
                        static_cast<double>(counters_.rx_bad_session),
                        static_cast<double>(counters_.rx_oversized),
                        static_cast<double>(counters_.rx_truncated),
                        static_cast<double>(counters_.rx_kernel_dropped)};
  for (std::size_t j = 0; j < values.size() && j < std::size(all); ++j) values[j] = all[j];
}

void UdpVehicle::count_fault(CodecStatus status, const Datagram& datagram) noexcept {
  counters_.last_reject = datagram.truncated ? CodecStatus::bad_length : status;
  switch (fault_of(status, datagram.size, datagram.truncated,
                   sensor_packet_size(settings_->security))) {
    case DatagramFault::oversized:
      ++counters_.rx_oversized;
      break;
    case DatagramFault::truncated:
      ++counters_.rx_truncated;
      break;
    case DatagramFault::bad_mac:
      ++counters_.rx_bad_mac;
      break;
    case DatagramFault::bad_crc:
      ++counters_.rx_bad_crc;
      break;
    case DatagramFault::malformed:
      ++counters_.rx_malformed;
      break;
  }
}

bool UdpVehicle::in_session(const SensorPacket& packet) noexcept {
  if (settings_->security.insecure()) return true;
  switch (gate_.classify(packet)) {
    case SessionVerdict::current:
      return true;
    case SessionVerdict::unconfirmed:
      ++startup_unanswered_;
      return false;
    case SessionVerdict::foreign:
      ++counters_.rx_bad_session;
      return false;
  }
  return false;
}

void UdpVehicle::handle(std::span<const std::uint8_t> bytes, const Datagram& datagram) noexcept {
  if (datagram.from != settings_->peer) {
    ++counters_.rx_foreign;
    return;
  }
  // Only authentic packets of this run's session reach the sequence filter: a forged or
  // replayed one cannot move its window (a jumped sequence would shut out the real gateway).
  const Decoded<SensorPacket> decoded = datagram.truncated
                                            ? Decoded<SensorPacket>{CodecStatus::bad_length}
                                            : decode_sensor_for(settings_->security, bytes);
  if (!decoded.ok()) return count_fault(decoded.status, datagram);
  if (!in_session(decoded.packet)) return;
  accept(decoded.packet, datagram);
}

void UdpVehicle::accept(const SensorPacket& packet, const Datagram& datagram) noexcept {
  switch (filter_.classify(packet.sequence, packet.timestamp_ns)) {
    case PacketVerdict::accepted:
      ++counters_.rx_ok;
      latest_ = packet;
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
    kernel_drops_seen_ = std::max<std::uint64_t>(kernel_drops_seen_, datagram.kernel_drops_total);
    counters_.rx_kernel_dropped = kernel_drops_seen_ - kernel_drops_at_activate_;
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
  packet.session = gate_.own_session();
  packet.peer_session = gate_.gateway_session();
  const Encoded encoded = encode_for(settings_->security, packet, send_buffer_);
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

void UdpVehicle::send_hello() noexcept {
  CommandPacket hello;
  hello.sequence = ++command_sequence_;
  hello.timestamp_ns = static_cast<std::uint64_t>(monotonic_ns());
  hello.mode = WireCommandMode::hello;
  hello.session = gate_.own_session();
  const Encoded encoded = encode_for(settings_->security, hello, send_buffer_);
  if (encoded.ok() &&
      socket_->send_to(std::span<const std::uint8_t>(send_buffer_.data(), encoded.size),
                       settings_->peer)) {
    ++counters_.tx_ok;
  } else {
    ++counters_.tx_failed;
  }
}

TickStatus UdpVehicle::write(const Command& command) noexcept {
  if (!settings_ || !socket_) return TickStatus::failed("udp not configured");
  if (!command.input.allFinite()) return TickStatus::failed("non-finite command");
  return send(command);
}

}  // namespace furrow::udp
