// furrow-vehicle-emulator: the simulated vehicle behind the gateway's UDP wire protocol.
#include <signal.h>

#include <atomic>
#include <iostream>
#include <string>
#include <vector>

#include "emulator_options.hpp"
#include "emulator_setup.hpp"
#include "furrow/udp/link_security.hpp"
#include "vehicle_emulator.hpp"

namespace {
std::atomic<bool> g_stop{false};

extern "C" void request_stop(int) {
  g_stop.store(true);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace furrow::emulator;
  const std::vector<std::string> arguments(argv + 1, argv + argc);
  const CommandLineResult parsed = parse_command_line(arguments);
  if (!parsed.error.empty()) {
    std::cerr << "furrow-vehicle-emulator: " << parsed.error << "\n"
              << "try 'furrow-vehicle-emulator --help'\n";
    return 2;
  }
  if (parsed.options.help) {
    std::cout << usage_text();
    return 0;
  }
  if (const auto& file = parsed.options.generate_key; !file.empty()) {
    const furrow::runtime::Status written = furrow::udp::generate_link_key_file(file);
    if (!written) {
      std::cerr << "furrow-vehicle-emulator: --generate-key: " << written.message() << "\n";
      return 3;
    }
    std::cout << "wrote a new " << furrow::udp::kLinkKeySize << "-byte link key to "
              << file.string() << " (mode 0600); name it in the core's [hardware] key_file and "
              << "give it here with --key " << file.string() << "\n";
    return 0;
  }
  SetupResult loaded = load_setup(parsed.options);
  if (!loaded.setup) {
    for (const auto& error : loaded.errors)
      std::cerr << "furrow-vehicle-emulator: " << error << "\n";
    return 3;
  }
  std::string error;
  std::unique_ptr<VehicleEmulator> emulator =
      VehicleEmulator::create(std::move(loaded.setup), error);
  if (!emulator) {
    std::cerr << "furrow-vehicle-emulator: " << error << "\n";
    return error.rfind("--bind", 0) == 0 ? 5 : 3;
  }
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  emulator->run(g_stop);
  return 0;
}
