// PurePursuitController::feedback allocates nothing, on the good path and the failure paths.
// allocation_counter.hpp replaces the global operator new to count heap allocations.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#include "allocation_counter.hpp"
#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/runtime/parameter_checks.hpp"
#include "pure_pursuit_controller.hpp"
#include "test_references.hpp"

namespace {
std::atomic<long>& heap_allocations = furrow::testing::allocation_count;
}  // namespace

namespace pure_pursuit {
namespace {

namespace fr = furrow::runtime;
namespace fm = furrow::model;

TEST(PurePursuitTick, AllocatesNothingOnAnyPath) {
  const testing::CircleReference circle(6.0, 1.0, 100.0, fm::VehicleConstants{});
  const fr::ParameterSchema schema = PurePursuitController::schema();
  fr::ParameterSet parameters = fr::defaults(schema);
  PurePursuitController controller;
  fr::PluginContext context;
  context.reference = &circle;
  ASSERT_TRUE(controller.configure(parameters, context));
  ASSERT_TRUE(controller.activate());

  fr::Estimate estimate;
  estimate.parameters = fm::full_traction(0.1);
  fr::Command previous;
  fr::Command command;
  double diagnostics[4] = {};
  const long before = heap_allocations.load();
  for (int k = 0; k < 200; ++k) {
    const double t = 0.2 * k;
    estimate.state = circle.at(t).state;
    estimate.state(fm::state::yt) += 0.3;  // Off the path, so every branch computes.
    (void)controller.feedback({t, &estimate, &circle, &previous}, command);
    controller.diagnostics(diagnostics);
    previous = command;
  }
  estimate.state(fm::state::v) = std::numeric_limits<double>::quiet_NaN();
  (void)controller.feedback({40.0, &estimate, &circle, &previous}, command);
  (void)controller.feedback({40.0, nullptr, &circle, &previous}, command);
  EXPECT_EQ(heap_allocations.load() - before, 0);

  // The counter does see allocations (so the zero above is not vacuous).
  const long probe_before = heap_allocations.load();
  std::vector<double> probe(16);
  EXPECT_GE(heap_allocations.load() - probe_before, 1);
  EXPECT_EQ(probe.size(), 16u);
}

// Negative control: the counter this file relies on sees a dynamic Eigen temporary, the
// regression a tick path is most likely to bring, so the tests above can fail.
TEST(PurePursuitTickNegativeControl, TheCounterSeesAnEigenTemporary) {
  EXPECT_GT(::furrow::testing::allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace pure_pursuit
