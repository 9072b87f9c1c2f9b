// The tick path allocates nothing: feedback() through initialisation, prediction, accepted
// and rejected updates, dropout and a non-finite reset, counted with a replaced operator new.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>

#include "allocation_counter.hpp"
#include "furrow/ekf/ekf_estimator.hpp"
#include "furrow/ekf/ekf_parameters.hpp"
#include "furrow/runtime/parameter_checks.hpp"
#include "synthetic_vehicle.hpp"

namespace {
std::atomic<bool>& counting = furrow::testing::allocation_gate;
std::atomic<long>& allocations = furrow::testing::gated_allocations;
}  // namespace

namespace furrow::ekf {
namespace {

namespace out = model::output;

TEST(EkfTickPath, FeedbackNeverAllocates) {
  const runtime::ParameterSchema schema = ekf_parameter_schema();
  runtime::ParameterSet parameters = runtime::defaults(schema);
  parameters.set("prediction_input", std::string("commanded"));
  EkfEstimator estimator;
  runtime::PluginContext context;
  ASSERT_TRUE(estimator.configure(parameters, context).is_ok());
  ASSERT_TRUE(estimator.activate().is_ok());
  std::vector<double> diagnostics(estimator.diagnostic_names().size());

  testing::SyntheticVehicle vehicle(testing::SyntheticVehicleOptions{.seed = 91});
  runtime::Estimate estimate;
  int failed = 0;
  counting = true;
  for (int step = 0; step < 200; ++step) {
    runtime::Measurement measurement = vehicle.measurement();
    runtime::Command command = vehicle.previous_command();
    if (step < 3) measurement.valid[out::xt] = false;                 // Waiting for a fix.
    if (step >= 40 && step < 45) measurement.values(out::xt) += 3.0;  // Rejected.
    if (step >= 60 && step < 80) measurement.valid[out::yi] = false;  // Dropout.
    if (step == 100) command.input(0) = std::numeric_limits<double>::quiet_NaN();  // Reset.
    if (!estimator.feedback(measurement, command, estimate).usable()) ++failed;
    estimator.diagnostics(diagnostics);
    counting = false;
    vehicle.advance();
    counting = true;
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_EQ(failed, 4) << "three ticks waiting for the fix, one reset";
  EXPECT_EQ(estimator.filter()->counters().rejected_gnss, 5u);
  EXPECT_EQ(estimator.filter()->counters().resets, 1u);
}

// Negative control: the counter this file relies on sees a dynamic Eigen temporary, the
// regression a tick path is most likely to bring, so the tests above can fail.
TEST(EkfTickPathNegativeControl, TheCounterSeesAnEigenTemporary) {
  EXPECT_GT(::furrow::testing::gated_allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace furrow::ekf
