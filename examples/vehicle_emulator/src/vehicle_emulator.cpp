#include "vehicle_emulator.hpp"

#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>

#include "furrow/udp/datagram_fault.hpp"
#include "furrow/udp/link_codec.hpp"

namespace furrow::emulator {

namespace {

/// A run command may answer a sensor packet at most this many packets old: the packets sent
/// within one command timeout, plus one in flight.
std::uint32_t freshness_packets(const EmulatorSettings& settings) {
  return static_cast<std::uint32_t>(
             std::ceil(settings.command_timeout_s * settings.sensor_rate_hz)) +
         1;
}

}  // namespace

std::unique_ptr<VehicleEmulator> VehicleEmulator::create(std::unique_ptr<EmulatorSetup> setup,
                                                         std::string& error) {
  udp::SocketOpenResult opened = udp::UdpSocket::open(setup->settings.bind);
  if (!opened.socket) {
    error = "--bind: " + opened.error;
    return nullptr;
  }
  std::unique_ptr<VehicleEmulator> emulator(
      new VehicleEmulator(std::move(setup), std::move(*opened.socket)));
  EmulatorSetup& s = *emulator->setup_;
  runtime::PluginContext context;
  context.instance_name = "hardware";
  context.vehicle = s.vehicle;
  context.period_s = 1.0 / s.settings.sensor_rate_hz;
  context.seed = s.seed;
  context.reference = s.reference.get();
  context.config_directory = s.config_directory;
  runtime::Status status = emulator->vehicle_.configure(s.sim_parameters, context);
  if (status) status = emulator->vehicle_.activate();
  if (!status) {
    error = "sim: " + status.message();
    return nullptr;
  }
  if (!s.settings.truth_log.empty()) {
    emulator->truth_log_ = std::fopen(s.settings.truth_log.c_str(), "w");
    if (emulator->truth_log_ == nullptr) {
      error =
          "--truth-log: cannot open " + s.settings.truth_log.string() + ": " + std::strerror(errno);
      return nullptr;
    }
    std::fputs(
        "t_s,xt,yt,psit,xi,yi,psii,v,delta_t,delta_i,hp,cmd_delta_t,cmd_delta_i,cmd_hp,cmd_mode,"
        "command_timeout,sensor_sequence\n",
        emulator->truth_log_);
  }
  return emulator;
}

VehicleEmulator::VehicleEmulator(std::unique_ptr<EmulatorSetup> setup, udp::UdpSocket socket)
    : setup_(std::move(setup)),
      socket_(std::move(socket)),
      watchdog_(setup_->settings.command_timeout_s),
      gate_(setup_->settings.security.insecure() ? 0 : udp::new_session_nonce(),
            freshness_packets(setup_->settings)) {}

VehicleEmulator::~VehicleEmulator() {
  if (truth_log_ != nullptr) std::fclose(truth_log_);
}

void VehicleEmulator::log(double now_s, const char* text) const noexcept {
  std::fprintf(stderr, "[%9.3f s] %s\n", now_s, text);
}

void VehicleEmulator::stop_vehicle() noexcept {
  runtime::Command stop = applied_;
  stop.mode = runtime::CommandMode::safe_stop;
  stop.input(model::input::hp) = 0.0;
  (void)vehicle_.write(stop);  // The sim holds both steering angles and drives HP to 0.
  applied_ = stop;
}

void VehicleEmulator::apply(const udp::CommandPacket& packet, double now_s) noexcept {
  if (watchdog_.command_received(now_s)) log(now_s, "commands resumed");
  runtime::Command command;
  command.input << packet.delta_t_rad, packet.delta_i_rad, packet.hp_pct;
  if (packet.mode == udp::WireCommandMode::safe_stop) {
    if (!core_safe_stop_) log(now_s, "safe stop commanded by the core: vehicle stopping");
    core_safe_stop_ = true;
    gate_.reopen();  // the core let go: another may take over
    stop_vehicle();
    return;
  }
  core_safe_stop_ = false;
  command.mode = runtime::CommandMode::run;
  if (vehicle_.write(command).usable()) applied_ = command;
}

void VehicleEmulator::count_fault(udp::CodecStatus status, const udp::Datagram& datagram) noexcept {
  switch (udp::fault_of(status, datagram.size, datagram.truncated,
                        udp::command_packet_size(setup_->settings.security))) {
    case udp::DatagramFault::oversized:
      ++counters_.command_oversized;
      break;
    case udp::DatagramFault::truncated:
      ++counters_.command_truncated;
      break;
    case udp::DatagramFault::bad_mac:
      ++counters_.command_bad_mac;
      break;
    case udp::DatagramFault::bad_crc:
    case udp::DatagramFault::malformed:
      ++counters_.command_malformed;
      break;
  }
}

void VehicleEmulator::receive_command(std::span<const std::uint8_t> bytes,
                                      const udp::Datagram& datagram, double now_s) noexcept {
  if (datagram.from != setup_->settings.peer) {
    ++counters_.command_foreign;
    return;
  }
  const udp::Decoded<udp::CommandPacket> decoded =
      datagram.truncated ? udp::Decoded<udp::CommandPacket>{udp::CodecStatus::bad_length}
                         : udp::decode_command_for(setup_->settings.security, bytes);
  if (!decoded.ok()) return count_fault(decoded.status, datagram);
  switch (gate_.classify(decoded.packet, sensor_sequence_)) {
    case CommandVerdict::obey:
      ++counters_.command_ok;
      apply(decoded.packet, now_s);
      break;
    case CommandVerdict::hello:
      ++counters_.hellos;
      break;
    case CommandVerdict::wrong_session:
      ++counters_.command_bad_session;
      break;
    case CommandVerdict::stale:
      ++counters_.command_stale;
      break;
    case CommandVerdict::old:
      ++counters_.command_old;
      break;
  }
}

void VehicleEmulator::poll_commands(double now_s) noexcept {
  for (int i = 0; i < 1024; ++i) {
    udp::Datagram datagram;
    if (socket_.receive(receive_buffer_, datagram) != udp::ReceiveOutcome::datagram) return;
    receive_command(std::span<const std::uint8_t>(receive_buffer_.data(), datagram.size), datagram,
                    now_s);
  }
}

void VehicleEmulator::send_sensor_packet(const runtime::Measurement& measurement) noexcept {
  namespace out = model::output;
  udp::SensorPacket packet;
  packet.sequence = ++sensor_sequence_;
  packet.timestamp_ns = static_cast<std::uint64_t>(udp::monotonic_ns());
  for (int j = 0; j < model::kOutputSize; ++j) {
    packet.outputs[j] = measurement.values(j);
    if (measurement.valid[j]) packet.valid_bits |= static_cast<std::uint16_t>(1u << j);
  }
  // The sim's dropout invalidates both antennas at once; a receiver then reports no fix.
  packet.tractor_fix = measurement.valid[out::xt] && measurement.valid[out::yt]
                           ? udp::FixQuality::fixed_rtk
                           : udp::FixQuality::none;
  packet.trailer_fix = measurement.valid[out::xi] && measurement.valid[out::yi]
                           ? udp::FixQuality::fixed_rtk
                           : udp::FixQuality::none;
  packet.session = gate_.own_session();
  packet.peer_session = gate_.core_session();
  const udp::Encoded encoded = udp::encode_for(setup_->settings.security, packet, send_buffer_);
  if (encoded.ok() &&
      socket_.send_to(std::span<const std::uint8_t>(send_buffer_.data(), encoded.size),
                      setup_->settings.peer)) {
    ++counters_.sensor_sent;
  } else {
    ++counters_.sensor_send_failed;
  }
}

void VehicleEmulator::write_truth_row(double now_s) noexcept {
  if (truth_log_ == nullptr) return;
  runtime::TruthSample truth;
  if (!vehicle_.truth(truth)) return;
  const sim::PlantState& plant = vehicle_.plant_state();
  const auto& x = truth.state;
  std::fprintf(truth_log_,
               "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.6f,%.6f,%.4f,%d,%d,%u\n",
               now_s, x(0), x(1), x(2), x(3), x(4), x(5), x(6), plant(sim::plant::delta_t),
               plant(sim::plant::delta_i), plant(sim::plant::hp), applied_.input(0),
               applied_.input(1), applied_.input(2), static_cast<int>(applied_.mode),
               watchdog_.timed_out() ? 1 : 0, sensor_sequence_);
  std::fflush(truth_log_);  // Whole rows on disk even if the emulator is killed.
}

void VehicleEmulator::wait_for_step(std::int64_t start_ns, double step_s,
                                    runtime::Measurement& scratch,
                                    const std::atomic<bool>& stop) noexcept {
  const std::int64_t deadline_ns = start_ns + static_cast<std::int64_t>(std::llround(step_s * 1e9));
  while (!stop.load()) {
    const std::int64_t left_ns = deadline_ns - udp::monotonic_ns();
    if (left_ns <= 0) return;
    if (!socket_.wait_readable(static_cast<double>(left_ns) * 1e-9)) continue;
    // A command takes effect when it arrives, as on the gateway: the plant first reaches
    // that instant under the previous command.
    const double arrival_s = static_cast<double>(udp::monotonic_ns() - start_ns) * 1e-9;
    if (arrival_s < step_s && vehicle_.read(arrival_s, scratch).usable()) {
      poll_commands(arrival_s);
    } else {
      return;  // Due now: the step itself polls.
    }
  }
}

void VehicleEmulator::print_counters() const noexcept {
  const EmulatorCounters& c = counters_;
  auto n = [](std::uint64_t value) { return static_cast<unsigned long long>(value); };
  std::fprintf(stderr,
               "emulator: sensor packets sent %llu (failed %llu); commands applied %llu, "
               "malformed %llu, foreign %llu, old %llu, bad MAC %llu, other session %llu, "
               "stale %llu, oversized %llu, truncated %llu; hellos %llu; command timeouts %llu\n",
               n(c.sensor_sent), n(c.sensor_send_failed), n(c.command_ok), n(c.command_malformed),
               n(c.command_foreign), n(c.command_old), n(c.command_bad_mac),
               n(c.command_bad_session), n(c.command_stale), n(c.command_oversized),
               n(c.command_truncated), n(c.hellos), n(c.timeouts));
}

void VehicleEmulator::run(const std::atomic<bool>& stop) {
  const EmulatorSettings& settings = setup_->settings;
  const double physics_period_s = 1.0 / settings.physics_rate_hz;
  const double sensor_period_s = 1.0 / settings.sensor_rate_hz;
  if (settings.security.insecure()) {
    std::fprintf(stderr, "%s\n", udp::insecure_link_warning("emulator").c_str());
  }
  std::fprintf(stderr,
               "emulator: on %s, sending sensor packets to %s at %g Hz, physics at %g Hz, command "
               "timeout %g s, wire protocol v%d\n",
               socket_.local_endpoint().to_string().c_str(), settings.peer.to_string().c_str(),
               settings.sensor_rate_hz, settings.physics_rate_hz, settings.command_timeout_s,
               settings.security.insecure() ? 1 : 2);
  log(0.0, "waiting for commands");

  runtime::Measurement measurement;
  const std::int64_t start_ns = udp::monotonic_ns();
  double next_sensor_s = 0.0;
  for (std::uint64_t k = 0;; ++k) {
    const double now_s = static_cast<double>(k) * physics_period_s;
    if (settings.duration_s > 0.0 && now_s > settings.duration_s + 1e-9) break;
    wait_for_step(start_ns, now_s, measurement, stop);
    if (stop.load()) break;

    // The plant reaches now_s under the commands applied so far, then sees the new ones.
    if (!vehicle_.read(now_s, measurement).usable()) {
      log(now_s, "the simulated vehicle failed; stopping");
      break;
    }
    poll_commands(now_s);
    if (watchdog_.expired(now_s)) {
      ++counters_.timeouts;
      gate_.reopen();  // the core went quiet: a new one may take over
      stop_vehicle();
      char line[128];
      std::snprintf(line, sizeof(line),
                    "command timeout: vehicle stopped (no valid command for %.3f s)",
                    watchdog_.silence_s(now_s));
      log(now_s, line);
    }
    if (now_s + 1e-9 >= next_sensor_s) {
      send_sensor_packet(measurement);
      write_truth_row(now_s);
      next_sensor_s += sensor_period_s;
    }
  }
  print_counters();
}

}  // namespace furrow::emulator
