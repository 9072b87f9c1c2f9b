// The built libfurrow_ekf.so loads through the runtime's loader, declares itself an "ekf"
// estimator, and its instance runs the configure -> activate -> feedback path.

#include <gtest/gtest.h>

#include "furrow/runtime/parameter_checks.hpp"
#include "furrow/runtime/plugin_loader.hpp"
#include "synthetic_vehicle.hpp"

namespace furrow::ekf {
namespace {

TEST(EkfPluginLoading, LoadsAsAnEkfEstimatorAndEstimatesThroughItsHandle) {
  const runtime::PluginLoader loader({FURROW_PLUGIN_DIR});
  auto library = loader.open("ekf", runtime::PluginKind::estimator);
  ASSERT_TRUE(library.ok()) << library.error().message;
  const runtime::PluginDescriptor& descriptor = library.value()->descriptor();
  EXPECT_STREQ(descriptor.type_name, "ekf");
  EXPECT_EQ(descriptor.kind, runtime::PluginKind::estimator);

  const runtime::ParameterSchema schema = descriptor.schema();
  const runtime::ParameterSet parameters = runtime::defaults(schema);
  auto instance = runtime::create_instance<runtime::Estimator>(library.value());
  ASSERT_TRUE(instance.ok()) << instance.error().message;
  runtime::Estimator& estimator = *instance.value();
  runtime::PluginContext context;
  context.period_s = 0.2;
  ASSERT_TRUE(estimator.configure(parameters, context).is_ok());
  ASSERT_TRUE(estimator.activate().is_ok());

  testing::SyntheticVehicle vehicle(testing::SyntheticVehicleOptions{.seed = 81});
  runtime::Estimate estimate;
  ASSERT_TRUE(
      estimator.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).usable());
  for (int step = 1; step <= 60; ++step) {
    vehicle.advance();
    ASSERT_TRUE(
        estimator.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).usable());
  }
  // Converged to the GNSS level after 12 s (bound as in the dropout test).
  EXPECT_LT(testing::position_error_m(estimate.state, vehicle.truth()), 0.08);
  // Estimated traction (the default) on truth at full traction: within 0.05 of it.
  EXPECT_TRUE(estimate.traction_estimated);
  EXPECT_NEAR(estimate.parameters(model::param::mu), 1.0, 0.05);
  estimator.deactivate();
  estimator.cleanup();
}

}  // namespace
}  // namespace furrow::ekf
