// The NMHE's tick path (feedback and prepare, through the plugin class) allocates nothing,
// from the first measurement through a filling window, a full window, a GNSS dropout and a
// measurement with non-finite values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <type_traits>

#include "allocation_counter.hpp"
#include "furrow/nmhe/nmhe_estimator.hpp"
#include "nmhe_sim_drive.hpp"

namespace furrow::nmhe {
namespace {

static_assert(noexcept(std::declval<Nmhe&>().feedback(std::declval<const runtime::Measurement&>(),
                                                      std::declval<runtime::Estimate&>())));
static_assert(noexcept(std::declval<Nmhe&>().prepare()));

TEST(NmheTickPath, FeedbackAndPrepareAllocateNothing) {
  NmheEstimator estimator;
  runtime::PluginContext context;
  context.period_s = 0.2;
  ASSERT_TRUE(estimator.configure(runtime::ParameterSet{}, context).is_ok());
  ASSERT_TRUE(estimator.activate().is_ok());
  std::vector<double> diagnostics(estimator.diagnostic_names().size());

  static const testing::StartPose start;
  sim::SimulatedVehicle vehicle;
  runtime::ParameterSet sim_parameters = testing::wet_ground_parameters(5.0);
  sim_parameters.set("gnss.dropouts", std::vector<runtime::ParameterSet>{
                                          testing::table({{"start_s", 6.0}, {"duration_s", 2.0}})});
  ASSERT_TRUE(vehicle.configure(sim_parameters, testing::drive_context(start, 5)).is_ok());
  ASSERT_TRUE(vehicle.activate().is_ok());

  runtime::Measurement measurement;
  runtime::Estimate estimate;
  const runtime::Command none;
  long allocations = 0;
  int failed = 0;
  for (int k = 0; k < 60; ++k) {
    (void)vehicle.read(0.2 * k, measurement);
    if (k == 40) measurement.values(model::output::v) = std::numeric_limits<double>::quiet_NaN();
    allocations += furrow::testing::allocations_during([&] {
      failed += !estimator.feedback(measurement, none, estimate).usable();
      estimator.diagnostics(diagnostics);
      failed += !estimator.prepare().usable();
    });
    (void)vehicle.write(testing::slalom_command(0.2 * k));
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(failed, 0);
  EXPECT_TRUE(estimate.state.allFinite());
  EXPECT_EQ(diagnostics[5], 16.0);  // measured_nodes: the 3 s window is full (N + 1 nodes).
}

// Negative control: the counter this file relies on sees a dynamic Eigen temporary, the
// regression a tick path is most likely to bring, so the tests above can fail.
TEST(NmheTickPathNegativeControl, TheCounterSeesAnEigenTemporary) {
  EXPECT_GT(::furrow::testing::allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace furrow::nmhe
