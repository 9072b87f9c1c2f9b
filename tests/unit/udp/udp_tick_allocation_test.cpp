// The udp driver's tick path (read with every kind of bad packet queued, write, diagnostics)
// allocates no memory.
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
  Gateway gateway;
  gateway.driver = {kLoopback, driver_port};
  UdpSocket stranger = open_loopback_socket();
  UdpVehicle vehicle;
  ASSERT_TRUE(vehicle.configure(driver_parameters(driver_port, gateway.port()), hardware_context())
                  .is_ok());
  gateway.send(sample_sensor_packet(1, seconds_ns(1.0)));
  ASSERT_TRUE(vehicle.activate().is_ok());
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
    gateway.send(sample_sensor_packet(k, seconds_ns(1.0 + 0.2 * k)));
    gateway.send(sample_sensor_packet(k, seconds_ns(1.0 + 0.2 * k)));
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
  EXPECT_EQ(vehicle.counters().rx_foreign, 38u);
}

// Negative control: the counter this file relies on sees a dynamic Eigen temporary, the
// regression a tick path is most likely to bring, so the tests above can fail.
TEST(UdpTickPathNegativeControl, TheCounterSeesAnEigenTemporary) {
  EXPECT_GT(::furrow::testing::gated_allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace furrow::udp
