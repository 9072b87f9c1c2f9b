// Field rehearsal: `furrow run` with the udp driver against furrow-vehicle-emulator on loopback,
// in real time. Nominal tracking of the figure-8, the emulator dying under the core, and the
// core dying under the emulator.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "furrow/udp/authenticated_codec.hpp"
#include "furrow/udp/codec.hpp"
#include "furrow/udp/udp_socket.hpp"

namespace furrow::testing {
namespace {

constexpr std::uint32_t kLoopback = 0x7F000001;

std::uint16_t free_port() {
  udp::SocketOpenResult opened = udp::UdpSocket::open({kLoopback, 0});
  if (!opened.socket) throw std::runtime_error(opened.error);
  return opened.socket->local_endpoint().port;
}

/// A link key as the docs make one: 32 random bytes in a new file of mode 0600.
udp::LinkKey write_key_file(const std::string& path, mode_t mode = 0600) {
  udp::LinkKey key;
  for (std::size_t i = 0; i < udp::kLinkKeySize; ++i) {
    key.bytes()[i] = static_cast<std::uint8_t>(37 * i + 11);
  }
  ::unlink(path.c_str());
  const int descriptor = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  EXPECT_GE(descriptor, 0) << path;
  EXPECT_EQ(::write(descriptor, key.data(), udp::kLinkKeySize),
            static_cast<ssize_t>(udp::kLinkKeySize));
  ::close(descriptor);
  ::chmod(path.c_str(), mode);
  return key;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t short_rows = 0;  ///< Rows with fewer or more fields than the header.

  std::size_t column(const std::string& name) const {
    for (std::size_t j = 0; j < header.size(); ++j) {
      if (header[j] == name) return j;
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double number(std::size_t row, const std::string& name) const {
    const std::string& text = rows[row][column(name)];
    return text.empty() ? std::nan("") : std::stod(text);
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

Csv read_csv(const std::string& path) {
  Csv csv;
  std::stringstream text(read_text_file(path));
  std::string line;
  if (std::getline(text, line)) csv.header = split(line);
  while (std::getline(text, line)) {
    std::vector<std::string> fields = split(line);
    if (fields.size() != csv.header.size()) {
      ++csv.short_rows;
      continue;
    }
    csv.rows.push_back(std::move(fields));
  }
  return csv;
}

/// Emulator and core on fresh loopback ports, the emulator started and ready.
class FieldRun : public ::testing::Test {
 protected:
  void SetUp() override {
    directory = private_directory(
        "field-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    emulator_port = free_port();
    core_port = free_port();
    key_file = directory + "/link.key";
    key = write_key_file(key_file);
  }

  void start_emulator(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> arguments = {
        "--config",     "configs/scenarios/figure8_wet.toml",
        "--bind",       "127.0.0.1:" + std::to_string(emulator_port),
        "--peer",       "127.0.0.1:" + std::to_string(core_port),
        "--duration-s", "55",
        "--truth-log",  directory + "/truth.csv",
        "--key",        key_file};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    emulator.emplace("furrow-vehicle-emulator", arguments, directory + "/emulator");
    ASSERT_TRUE(emulator->wait_for_stderr("waiting for commands", 10.0)) << emulator->err();
  }

  void start_core(double duration_s) {
    core.emplace("furrow",
                 std::vector<std::string>{
                     "run", "configs/field_ekf_pure_pursuit.toml", "--out", directory + "/run",
                     "--quiet", "--set", "run.duration_s=" + std::to_string(duration_s), "--set",
                     "hardware.bind_address=\"127.0.0.1\"", "--set",
                     "hardware.bind_port=" + std::to_string(core_port), "--set",
                     "hardware.peer_port=" + std::to_string(emulator_port), "--set",
                     "hardware.key_file=\"" + key_file + "\""},
                 directory + "/core");
  }

  std::string directory;
  std::string key_file;
  udp::LinkKey key;
  std::uint16_t emulator_port = 0, core_port = 0;
  std::optional<ChildProcess> emulator, core;
};

TEST(FieldConfigs, BothShippedFieldConfigsCheckCleanlyWithAPrivateKey) {
  const std::string directory = private_directory("field-check");
  const std::string key_file = directory + "/link.key";
  write_key_file(key_file);
  ChildProcess check(
      "furrow",
      {"check", "configs/field_ekf_pure_pursuit.toml", "configs/field_nmhe_nmpc.toml", "--set",
       "hardware.key_file=\"" + key_file + "\""},
      directory + "/check");
  EXPECT_EQ(check.wait(30.0), 0) << check.err();
  EXPECT_EQ(check.out(),
            "configs/field_ekf_pure_pursuit.toml: ok (ekf + pure_pursuit on udp)\n"
            "configs/field_nmhe_nmpc.toml: ok (nmhe + nmpc on udp)\n");
}

/// The newest authentic sensor packet queued on `socket` (waiting up to 1 s for one).
std::optional<udp::SensorPacket> newest_sensor_packet(udp::UdpSocket& socket,
                                                      const udp::LinkKey& key) {
  std::optional<udp::SensorPacket> newest;
  std::array<std::uint8_t, udp::kMaxDatagramSize> buffer{};
  for (int attempt = 0; attempt < 20 && !newest; ++attempt) {
    socket.wait_readable(0.05);
    udp::Datagram datagram;
    while (socket.receive(buffer, datagram) == udp::ReceiveOutcome::datagram) {
      const auto decoded =
          udp::decode_sensor_v2(std::span<const std::uint8_t>(buffer.data(), datagram.size), key);
      if (decoded.ok()) newest = decoded.packet;
    }
  }
  return newest;
}

TEST(FieldConfigs, CheckAndRunRefuseAKeyOthersCanReadWithExitCode3) {
  const std::string directory = private_directory("field-open-key");
  const std::string key_file = directory + "/link.key";
  write_key_file(key_file, 0644);
  const std::string expected = "hardware.key_file: " + key_file +
                               ": readable or writable by group or others (mode 0644); a key "
                               "must be private: chmod 600 " +
                               key_file;
  for (const std::string command : {"check", "run"}) {
    std::vector<std::string> arguments = {command, "configs/field_ekf_pure_pursuit.toml", "--set",
                                          "hardware.key_file=\"" + key_file + "\""};
    if (command == "run") arguments.insert(arguments.end(), {"--out", directory + "/run"});
    ChildProcess refused("furrow", arguments, directory + "/" + command);
    EXPECT_EQ(refused.wait(30.0), 3) << command << "\n" << refused.err();
    EXPECT_NE(refused.err().find(expected), std::string::npos) << command << "\n" << refused.err();
  }
}

// The attacks on the emulator's command port, from the core's own address and port (as a
// spoofing attacker would send them), then one correctly keyed command as the negative
// control: only that one moves the actuators.
TEST_F(FieldRun, EmulatorObeysOnlyAuthenticCurrentCommandsFromItsPeer) {
  start_emulator();
  const udp::Ipv4Endpoint emulator_endpoint{kLoopback, emulator_port};
  udp::SocketOpenResult stranger = udp::UdpSocket::open({kLoopback, 0});
  udp::SocketOpenResult peer = udp::UdpSocket::open({kLoopback, core_port});
  ASSERT_TRUE(stranger.socket && peer.socket);
  const std::optional<udp::SensorPacket> first = newest_sensor_packet(*peer.socket, key);
  ASSERT_TRUE(first) << "no authentic sensor packet from the emulator";
  const std::uint64_t core_session = 0x1234'5678'9ABC'DEF0;
  udp::LinkKey wrong_key = key;
  wrong_key.bytes()[0] ^= 0x01;

  auto command = [&](std::uint32_t sequence, double hp_pct, const udp::LinkKey& with) {
    udp::CommandPacket packet;
    packet.sequence = sequence;
    packet.hp_pct = hp_pct;
    packet.session = core_session;
    packet.peer_session = first->session;
    packet.sensor_sequence_echo = first->sequence;
    std::vector<std::uint8_t> bytes(udp::kCommandPacketSizeV2);
    EXPECT_TRUE(udp::encode_v2(packet, with, bytes).ok());
    return bytes;
  };
  auto send = [&](udp::UdpSocket& from, const std::vector<std::uint8_t>& bytes) {
    ASSERT_TRUE(from.send_to(bytes, emulator_endpoint));
  };
  for (std::uint32_t k = 1; k <= 5; ++k) send(*stranger.socket, command(k, 100.0, key));
  for (std::uint32_t k = 1; k <= 3; ++k) send(*peer.socket, command(k, 100.0, wrong_key));
  std::vector<std::uint8_t> flipped = command(1, 50.0, key);
  flipped[40 + 16] ^= 0x40;  // the hydrostat set point, under a MAC that no longer fits
  send(*peer.socket, flipped);
  std::array<std::uint8_t, udp::kCommandPacketSize> v1{};
  udp::CommandPacket v1_packet;
  v1_packet.sequence = 9;
  v1_packet.hp_pct = 100.0;
  ASSERT_TRUE(udp::encode(v1_packet, v1).ok());
  ASSERT_TRUE(peer.socket->send_to(v1, emulator_endpoint));  // v1 format: malformed
  udp::SensorPacket reflected = *first;
  std::vector<std::uint8_t> sensor_bytes(udp::kSensorPacketSizeV2);
  ASSERT_TRUE(udp::encode_v2(reflected, key, sensor_bytes).ok());
  send(*peer.socket, sensor_bytes);  // authentic, but larger than a command: oversized
  send(*peer.socket, std::vector<std::uint8_t>(3000, 0x46));
  std::vector<std::uint8_t> truncated = command(1, 100.0, key);
  truncated.resize(60);
  send(*peer.socket, truncated);
  send(*peer.socket, command(1, 100.0, key));  // keyed, but before this core's hello

  // The negative control: hello, then one correctly keyed command answering a fresh packet.
  udp::CommandPacket hello;
  hello.sequence = 1;
  hello.mode = udp::WireCommandMode::hello;
  hello.session = core_session;
  std::vector<std::uint8_t> hello_bytes(udp::kCommandPacketSizeV2);
  ASSERT_TRUE(udp::encode_v2(hello, key, hello_bytes).ok());
  send(*peer.socket, hello_bytes);
  const std::vector<std::uint8_t> obeyed = command(2, 50.0, key);
  send(*peer.socket, obeyed);
  send(*peer.socket, obeyed);  // replayed: dropped as old
  udp::CommandPacket other;    // keyed, but another core's session
  other.sequence = 3;
  other.hp_pct = 90.0;
  other.session = core_session + 1;
  other.peer_session = first->session;
  other.sensor_sequence_echo = first->sequence;
  std::vector<std::uint8_t> other_bytes(udp::kCommandPacketSizeV2);
  ASSERT_TRUE(udp::encode_v2(other, key, other_bytes).ok());
  send(*peer.socket, other_bytes);
  std::vector<std::uint8_t> stale = command(4, 90.0, key);
  udp::CommandPacket stale_packet;  // answers a sensor packet the emulator never sent yet
  stale_packet.sequence = 4;
  stale_packet.hp_pct = 90.0;
  stale_packet.session = core_session;
  stale_packet.peer_session = first->session;
  stale_packet.sensor_sequence_echo = first->sequence - 50;
  ASSERT_TRUE(udp::encode_v2(stale_packet, key, stale).ok());
  send(*peer.socket, stale);

  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  emulator->signal(SIGTERM);
  EXPECT_EQ(emulator->wait(5.0), 0);
  EXPECT_NE(emulator->err().find("commands applied 1, malformed 1, foreign 5, old 1, bad MAC 4, "
                                 "other session 2, stale 1, oversized 2, truncated 1; hellos 1"),
            std::string::npos)
      << emulator->err();
  const Csv truth = read_csv(directory + "/truth.csv");
  ASSERT_FALSE(truth.rows.empty());
  double highest_hp_pct = 0.0;
  for (std::size_t i = 0; i < truth.rows.size(); ++i) {
    highest_hp_pct = std::max(highest_hp_pct, truth.number(i, "cmd_hp"));
  }
  EXPECT_EQ(highest_hp_pct, 50.0);  // never the forged 90 or 100 %
  EXPECT_EQ(truth.number(truth.rows.size() - 1, "cmd_hp"), 50.0);
}

TEST_F(FieldRun, EmulatorRefusesAKeyOthersCanRead) {
  ::chmod(key_file.c_str(), 0644);
  ChildProcess refused("furrow-vehicle-emulator",
                       {"--config", "configs/scenarios/figure8_wet.toml", "--key", key_file},
                       directory + "/refused");
  EXPECT_EQ(refused.wait(10.0), 3);
  EXPECT_NE(refused.err().find("--key: " + key_file +
                               ": readable or writable by group or others (mode 0644)"),
            std::string::npos)
      << refused.err();
}

TEST_F(FieldRun, TracksTheFigure8OverTheEmulatorAndExitsZero) {
  start_emulator();
  start_core(24.0);
  const int exit_code = core->wait(50.0);
  ASSERT_EQ(exit_code, 0) << core->err();
  ASSERT_TRUE(emulator->wait_for_stderr("safe stop commanded by the core", 5.0)) << emulator->err();
  emulator->signal(SIGTERM);
  EXPECT_EQ(emulator->wait(5.0), 0);

  const std::string summary = read_text_file(directory + "/run/summary.json");
  EXPECT_NE(summary.find("\"source\": \"measured\""), std::string::npos) << summary;
  const Csv log = read_csv(directory + "/run/log.csv");
  EXPECT_EQ(log.short_rows, 0u);
  ASSERT_GE(log.rows.size(), 121u);  // t = 0 .. 24 s every 0.2 s

  // Tracking from the measured GNSS positions against the reference at the same time (the
  // udp driver has no truth). The vehicle starts at rest and lags by up to v_ref * tau =
  // 1 m/s * 2.05 s while the hydrostat spins up; from t = 8 s on it is on the figure.
  // Bounds: the simulated run of the same pair stays within 1 m after start-up with means
  // under 0.5 m; real time adds up to one period (0.2 s = 0.2 m at 1 m/s) of sensor delay.
  double sum_m = 0.0, max_m = 0.0;
  int samples = 0;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    if (log.number(i, "t") < 8.0) continue;
    const double error_m = log.number(i, "err_tractor_m");
    if (!std::isfinite(error_m)) continue;  // a tick without a new sensor packet
    sum_m += error_m;
    max_m = std::max(max_m, error_m);
    ++samples;
  }
  ASSERT_GE(samples, 70);  // of 81 ticks from 8 s to 24 s; some may see no new packet
  EXPECT_LT(max_m, 1.2);
  EXPECT_LT(sum_m / samples, 0.7);

  // The link was clean: nothing malformed, forged, of another session or foreign, nearly
  // every tick had a new packet.
  const std::size_t last = log.rows.size() - 1;
  EXPECT_EQ(log.number(last, "hw_rx_malformed"), 0.0);
  EXPECT_EQ(log.number(last, "hw_rx_bad_crc"), 0.0);
  EXPECT_EQ(log.number(last, "hw_rx_foreign"), 0.0);
  EXPECT_EQ(log.number(last, "hw_rx_bad_mac"), 0.0);
  EXPECT_EQ(log.number(last, "hw_rx_bad_session"), 0.0);
  EXPECT_GE(log.number(last, "hw_rx_ok"), 0.9 * static_cast<double>(log.rows.size()));

  // The emulator's truth: the vehicle really drove (about 1 m/s for 24 s).
  const Csv truth = read_csv(directory + "/truth.csv");
  EXPECT_EQ(truth.short_rows, 0u);
  double path_m = 0.0;
  for (std::size_t i = 1; i < truth.rows.size(); ++i) {
    path_m += std::hypot(truth.number(i, "xt") - truth.number(i - 1, "xt"),
                         truth.number(i, "yt") - truth.number(i - 1, "yt"));
  }
  EXPECT_GT(path_m, 18.0);
  EXPECT_LT(path_m, 30.0);
}

TEST_F(FieldRun, EmulatorKilledMidRunEndsTheRunWithASafeStopAndTheSensorTimeoutCode) {
  start_emulator();
  start_core(40.0);
  std::this_thread::sleep_for(std::chrono::seconds(6));
  ASSERT_TRUE(core->running()) << core->err();
  emulator->signal(SIGKILL);
  EXPECT_EQ(emulator->wait(5.0), 128 + SIGKILL);
  // Take the emulator's place to see what the core sends after it lost its sensors.
  udp::SocketOpenResult listener = udp::UdpSocket::open({kLoopback, emulator_port});
  ASSERT_TRUE(listener.socket) << listener.error;

  // run.sensor_timeout_s = 1 s: the run ends about 1 s after the last packet.
  const int exit_code = core->wait(10.0);
  EXPECT_EQ(exit_code, 8) << core->err();
  EXPECT_NE(core->err().find("no sensor data for"), std::string::npos) << core->err();

  bool safe_stop_seen = false;
  std::array<std::uint8_t, udp::kMaxDatagramSize> buffer{};
  udp::Datagram datagram;
  while (listener.socket->receive(buffer, datagram) == udp::ReceiveOutcome::datagram) {
    const auto decoded =
        udp::decode_command_v2(std::span<const std::uint8_t>(buffer.data(), datagram.size), key);
    ASSERT_TRUE(decoded.ok()) << decoded.message;
    if (decoded.packet.mode == udp::WireCommandMode::safe_stop) {
      safe_stop_seen = true;
      EXPECT_EQ(decoded.packet.hp_pct, 0.0);
    }
  }
  EXPECT_TRUE(safe_stop_seen);

  const Csv log = read_csv(directory + "/run/log.csv");
  EXPECT_EQ(log.short_rows, 0u);
  ASSERT_GE(log.rows.size(), 30u);
  const std::size_t last = log.rows.size() - 1;
  EXPECT_EQ(log.number(last, "cmd_mode"), 1.0);  // the safe stop is the final logged tick
  EXPECT_EQ(log.number(last, "cmd_hp"), 0.0);
  EXPECT_NE(read_text_file(directory + "/run/summary.json").find("\"exit_code\": 8"),
            std::string::npos);
}

TEST_F(FieldRun, CoreKilledTheEmulatorStopsTheVehicleWithinItsCommandTimeout) {
  const double timeout_s = 0.5;
  start_emulator({"--command-timeout-s", "0.5"});
  start_core(40.0);
  std::this_thread::sleep_for(std::chrono::seconds(8));
  ASSERT_TRUE(core->running()) << core->err();
  core->signal(SIGKILL);
  EXPECT_EQ(core->wait(5.0), 128 + SIGKILL);
  ASSERT_TRUE(emulator->wait_for_stderr("command timeout: vehicle stopped", 3.0))
      << emulator->err();
  std::this_thread::sleep_for(std::chrono::seconds(3));
  emulator->signal(SIGTERM);
  EXPECT_EQ(emulator->wait(5.0), 0);

  // "command timeout: vehicle stopped (no valid command for X s)": X exceeds the timeout by
  // at most one physics step (20 ms) plus scheduling slack.
  const std::string err = emulator->err();
  const std::size_t at = err.find("no valid command for ");
  ASSERT_NE(at, std::string::npos) << err;
  const double silence_s = std::stod(err.substr(at + 21));
  EXPECT_GT(silence_s, timeout_s);
  EXPECT_LT(silence_s, timeout_s + 0.1);

  // From the timeout on the hydrostat is commanded to 0 with the steering held, and the
  // vehicle slows: v decays with the speed time constant (2.05 s) once the hydrostat is back.
  const Csv truth = read_csv(directory + "/truth.csv");
  EXPECT_EQ(truth.short_rows, 0u);
  std::size_t stopped = truth.rows.size();
  for (std::size_t i = 0; i < truth.rows.size(); ++i) {
    if (truth.number(i, "command_timeout") == 1.0) {
      stopped = i;
      break;
    }
  }
  ASSERT_LT(stopped, truth.rows.size());
  const double speed_at_stop = truth.number(stopped, "v");
  EXPECT_GT(speed_at_stop, 0.5);  // it was driving
  for (std::size_t i = stopped; i < truth.rows.size(); ++i) {
    EXPECT_EQ(truth.number(i, "cmd_hp"), 0.0);
    EXPECT_EQ(truth.number(i, "cmd_mode"), 1.0);
    EXPECT_EQ(truth.number(i, "cmd_delta_t"), truth.number(stopped, "cmd_delta_t"));
  }
  const std::size_t last = truth.rows.size() - 1;
  EXPECT_GT(truth.number(last, "t_s") - truth.number(stopped, "t_s"), 2.5);
  EXPECT_LT(truth.number(last, "hp"), truth.number(stopped, "hp"));
  EXPECT_LT(truth.number(last, "v"), 0.6 * speed_at_stop);  // measured: 0.37
}

}  // namespace
}  // namespace furrow::testing
