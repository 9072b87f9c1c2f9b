#include "emulator_options.hpp"

#include <charconv>
#include <cmath>

namespace furrow::emulator {

namespace {

std::optional<double> parse_real(const std::string& text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::optional<std::uint64_t> parse_unsigned(const std::string& text) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

}  // namespace

std::optional<udp::Ipv4Endpoint> parse_endpoint(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos) return std::nullopt;
  const auto address = udp::parse_ipv4(text.substr(0, colon));
  const auto port = parse_unsigned(text.substr(colon + 1));
  if (!address || !port || *port < 1 || *port > 65535) return std::nullopt;
  return udp::Ipv4Endpoint{*address, static_cast<std::uint16_t>(*port)};
}

std::string usage_text() {
  return R"(usage: furrow-vehicle-emulator [options]

Runs the simulated tractor-trailer (the "sim" hardware's physics and sensors) in real time
behind the vehicle gateway's UDP wire protocol (docs/wire-protocol.md), so `furrow run` with
the "udp" hardware drives it as it would drive the real vehicle (docs/field-run.md).

options:
  --config FILE          scenario to emulate: its [vehicle], [reference], [hardware] (sim
                         parameters, type "sim"), [run].seed and [emulator] tables are read;
                         e.g. configs/scenarios/figure8_wet.toml. Default: built-in defaults.
  --bind ADDR:PORT       where sensor packets leave from and commands arrive (default
                         0.0.0.0:47000)
  --peer ADDR:PORT       the core; commands from anyone else are dropped, sensor packets go
                         there (default 127.0.0.1:47001)
  --duration-s S         stop after S seconds (default 0: until SIGINT/SIGTERM)
  --seed N               noise seed (default: [hardware].seed, else [run].seed, else 1)
  --sensor-rate-hz HZ    sensor packets per second (default 5)
  --physics-rate-hz HZ   plant updates per second (default 50)
  --command-timeout-s S  no valid command for S seconds: hydrostat to 0, steering held
                         (default 1)
  --truth-log FILE       write the true state at every sensor packet as CSV
  --key FILE             the link key (32 bytes, mode 0600), the file the core's
                         [hardware] key_file names: wire protocol v2, every packet
                         authenticated (default: [emulator].key_file)
  --insecure             wire protocol v1 instead: no authentication (the core needs
                         insecure = true); never on a network others can reach
  --generate-key FILE    write a new random key to FILE (created with mode 0600, never
                         overwritten) and exit
  --help                 this text

exit codes: 0 stopped by duration or signal (or key written), 2 usage error,
            3 configuration error (a missing, unprotected or wrong-size key included),
            5 socket setup error
)";
}

CommandLineResult parse_command_line(const std::vector<std::string>& arguments) {
  CommandLineResult result;
  CommandLine& options = result.options;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& flag = arguments[i];
    if (flag == "--help" || flag == "-h") {
      options.help = true;
      continue;
    }
    if (flag == "--insecure") {
      options.insecure = true;
      continue;
    }
    if (i + 1 >= arguments.size()) {
      result.error = flag.rfind("--", 0) == 0 ? flag + ": needs a value"
                                              : "unexpected argument '" + flag + "'";
      return result;
    }
    const std::string& value = arguments[++i];
    auto bad = [&](const char* expected) {
      result.error = flag + ": '" + value + "' is not " + expected;
    };
    auto positive = [&](std::optional<double>& out) {
      const auto parsed = parse_real(value);
      if (!parsed || *parsed <= 0.0) return bad("a number > 0");
      out = parsed;
    };
    if (flag == "--bind" || flag == "--peer") {
      const auto endpoint = parse_endpoint(value);
      if (!endpoint) {
        bad("an IPv4 address and port (a.b.c.d:port)");
      } else {
        (flag == "--bind" ? options.bind : options.peer) = endpoint;
      }
    } else if (flag == "--config") {
      options.config = value;
    } else if (flag == "--truth-log") {
      options.truth_log = value;
    } else if (flag == "--key") {
      options.key_file = value;
    } else if (flag == "--generate-key") {
      options.generate_key = value;
    } else if (flag == "--duration-s") {
      const auto parsed = parse_real(value);
      if (!parsed || *parsed < 0.0) {
        bad("a number >= 0");
      } else {
        options.duration_s = parsed;
      }
    } else if (flag == "--seed") {
      const auto parsed = parse_unsigned(value);
      if (!parsed) {
        bad("a non-negative integer");
      } else {
        options.seed = parsed;
      }
    } else if (flag == "--sensor-rate-hz") {
      positive(options.sensor_rate_hz);
    } else if (flag == "--physics-rate-hz") {
      positive(options.physics_rate_hz);
    } else if (flag == "--command-timeout-s") {
      positive(options.command_timeout_s);
    } else {
      result.error = "unknown option '" + flag + "'";
    }
    if (!result.error.empty()) return result;
  }
  return result;
}

}  // namespace furrow::emulator
