// The controller's request carries the tick's measurement: controllers read the measured
// actuator positions from it (no estimate carries them).

#include <gtest/gtest.h>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

TEST(ControlRequest, CarriesTheMeasurementOfItsOwnTick) {
  LoopDoubles doubles{2.0};
  rt::ControlLoop loop(quiet_settings(0.2, 2.0), doubles.participants());
  const std::atomic<bool> stop{false};
  const rt::RunReport report = loop.run(log_path_for("control_request"), stop);
  ASSERT_EQ(report.outcome, rt::RunOutcome::completed) << report.message;
  // ScriptedHardware measures x^t = t, so feedback k (t = 0.2 k) must see 0.2 k.
  const std::vector<double>& seen = doubles.controller.measured_xt;
  ASSERT_EQ(seen.size(), 11u);
  for (std::size_t k = 0; k < seen.size(); ++k) EXPECT_DOUBLE_EQ(seen[k], 0.2 * k) << k;
}

}  // namespace
}  // namespace furrow::testing
