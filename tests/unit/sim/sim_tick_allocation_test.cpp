// The sim's tick path (read, write, truth, diagnostics) allocates no memory, with every
// fault class injected.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "allocation_counter.hpp"
#include "furrow/sim/simulated_vehicle.hpp"
#include "sim_test_support.hpp"

namespace {
std::atomic<bool>& counting = furrow::testing::allocation_gate;
std::atomic<long>& allocations = furrow::testing::gated_allocations;
}  // namespace

namespace furrow::sim {
namespace {

TEST(SimTickPath, ReadWriteTruthAndDiagnosticsAllocateNothing) {
  runtime::ParameterSet parameters;
  parameters.set("traction.mode", std::string("patches"));
  parameters.set("traction.patches",
                 std::vector<runtime::ParameterSet>{testing::table({{"x_min_m", 2.0},
                                                                    {"x_max_m", 8.0},
                                                                    {"y_min_m", -3.0},
                                                                    {"y_max_m", 3.0},
                                                                    {"mu", 0.6},
                                                                    {"kappa", 0.7},
                                                                    {"eta", 0.8}})});
  parameters.set("gnss.dropouts", std::vector<runtime::ParameterSet>{
                                      testing::table({{"start_s", 3.0}, {"duration_s", 2.0}})});
  parameters.set("gnss.outliers", std::vector<runtime::ParameterSet>{testing::table(
                                      {{"start_s", 6.0}, {"duration_s", 2.0}, {"offset_m", 1.0}})});
  // Every fault class, active for part of the run (docs/sim.md "Faults").
  auto fault = [](double start_s,
                  std::initializer_list<std::pair<const char*, runtime::ParameterValue>> rest) {
    runtime::ParameterSet set = testing::table(rest);
    set.set("start_s", start_s);
    set.set("duration_s", 2.0);
    return std::vector<runtime::ParameterSet>{set};
  };
  parameters.set("faults.sensors",
                 fault(1.0, {{"channel", std::string("all")}, {"mode", std::string("frozen")}}));
  parameters.set("faults.io_failures", fault(9.0, {{"call", std::string("read")}}));
  parameters.set("faults.io_latency",
                 fault(4.0, {{"call", std::string("write")}, {"latency_s", 1e-4}}));
  parameters.set("faults.actuators", fault(2.0, {{"actuator", std::string("hydrostat")},
                                                 {"mode", std::string("stuck")}}));
  parameters.set("faults.traction_losses", fault(5.0, {{"mu", 0.1}}));
  const testing::StraightLineReference reference(0.0, 0.0, 0.0, 1.0);
  SimulatedVehicle vehicle;
  ASSERT_TRUE(vehicle.configure(parameters, testing::make_context(reference)).is_ok());
  const std::vector<std::string> names = vehicle.diagnostic_names();
  std::vector<double> diagnostics(names.size());

  runtime::Measurement measurement;
  runtime::TruthSample truth;
  runtime::Command bad = testing::command(0.0, 0.0, std::nan(""));
  runtime::Command stop = testing::command(0.0, 0.0, 0.0);
  stop.mode = runtime::CommandMode::safe_stop;
  long failed_calls = 0;
  counting = true;
  for (int k = 0; k < 60; ++k) {
    const double t = 0.2 * k;
    failed_calls += !vehicle.read(t, measurement).usable();
    failed_calls += !vehicle.truth(truth);
    failed_calls += !vehicle.write(testing::command(0.2, 0.1, 70.0)).usable();
    (void)vehicle.write(bad);
    vehicle.diagnostics(diagnostics);
  }
  failed_calls += !vehicle.write(stop).usable();
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_EQ(failed_calls, 10);      // The reads in the read-failure window [9, 11) s.
  EXPECT_EQ(diagnostics[5], 60.0);  // The bad commands were seen and refused.
}

// Negative control: the counter this file relies on sees a dynamic Eigen temporary, the
// regression a tick path is most likely to bring, so the tests above can fail.
TEST(SimTickPathNegativeControl, TheCounterSeesAnEigenTemporary) {
  EXPECT_GT(::furrow::testing::gated_allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace furrow::sim
