// The udp driver's tick path (read with every kind of bad packet queued, MAC checks of wire
// protocol v2 included, write with its MAC, diagnostics) allocates no memory.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "allocation_counter.hpp"
#include "udp_test_support.hpp"

namespace {
std::atomic<bool>& counting = furrow::testing::allocation_gate;
std::atomic<long>& allocations = furrow::testing::gated_allocations;
}  // namespace

namespace furrow::udp {
namespace {

using namespace testing;

TEST(UdpTickPath, ReadWriteAndDiagnosticsAllocateNothing) {
  const std::uint16_t driver_port = free_port();
  KeyedGateway gateway;
  gateway.driver = {kLoopback, driver_port};
  UdpSocket stranger = open_loopback_socket();
  UdpVehicle vehicle;
  const std::string key_file = write_key_file(gateway.key, "allocation");
  runtime::ParameterSet parameters = driver_parameters(driver_port, gateway.port());
  parameters.set("insecure", false);
  parameters.set("key_file", key_file);
  ASSERT_TRUE(vehicle.configure(parameters, hardware_context()).is_ok());
  ::unlink(key_file.c_str());
  ASSERT_TRUE(activate_keyed(vehicle, gateway, sample_sensor_packet(1, seconds_ns(1.0))).is_ok());
  const std::vector<std::string> names = vehicle.diagnostic_names();
  std::vector<double> diagnostics(names.size());

  std::array<std::uint8_t, kMaxDatagramSize> junk{};
  junk.fill(0xAB);
  runtime::Measurement measurement;
  runtime::Command command;
  command.input << 0.1, 0.0, 50.0;
  long ok_reads = 0;
  for (std::uint32_t k = 2; k < 40; ++k) {
    // Sending is the test's business; only the driver's calls are counted.
    const std::vector<std::uint8_t> genuine =
        gateway.genuine(sample_sensor_packet(k, seconds_ns(1.0 + 0.2 * k)));
    gateway.send_bytes(genuine);
    gateway.send_bytes(genuine);
    std::vector<std::uint8_t> forged = genuine;
    forged[50] ^= 0x01;
    gateway.send_bytes(forged);
    gateway.send_bytes(std::span<const std::uint8_t>(junk.data(), 100 + k));
    ASSERT_TRUE(stranger.send_to(std::span<const std::uint8_t>(junk.data(), 50), gateway.driver));
    settle();
    counting = true;
    if (vehicle.read(0.2 * k, measurement).code == runtime::TickCode::ok) ++ok_reads;
    (void)vehicle.write(command);
    vehicle.diagnostics(diagnostics);
    counting = false;
  }
  vehicle.deactivate();
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_EQ(ok_reads, 38);
  EXPECT_EQ(vehicle.counters().rx_duplicate, 38u);
  EXPECT_EQ(vehicle.counters().rx_malformed, 38u);
  EXPECT_EQ(vehicle.counters().rx_bad_mac, 38u);
  EXPECT_EQ(vehicle.counters().rx_foreign, 38u);
}

// Negative control: the counter this file relies on sees a dynamic Eigen temporary, the
// regression a tick path is most likely to bring, so the tests above can fail.
TEST(UdpTickPathNegativeControl, TheCounterSeesAnEigenTemporary) {
  EXPECT_GT(::furrow::testing::gated_allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace furrow::udp
