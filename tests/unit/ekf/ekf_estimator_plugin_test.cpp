// The "ekf" plugin class through the runtime's Estimator interface: schema, configure
// (including rejected configurations), feedback and diagnostics.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "furrow/ekf/ekf_estimator.hpp"
#include "furrow/runtime/parameter_checks.hpp"
#include "synthetic_vehicle.hpp"

namespace furrow::ekf {
namespace {

runtime::PluginContext context() {
  runtime::PluginContext context;
  context.instance_name = "estimator";
  context.period_s = 0.2;
  return context;
}

TEST(EkfEstimatorPlugin, SchemaDeclaresEveryKeyWithUnitsRangesAndThePapersSigmas) {
  const runtime::ParameterSchema schema = EkfEstimator::schema();
  ASSERT_EQ(schema.specs().size(), 27u);
  for (const runtime::ParameterSpec& spec : schema.specs()) {
    EXPECT_FALSE(spec.doc.empty()) << spec.key;
  }
  const runtime::ParameterSpec* gnss = schema.find("noise.gnss_position_m");
  ASSERT_NE(gnss, nullptr);
  EXPECT_EQ(std::get<double>(*gnss->default_value), 0.03);
  EXPECT_EQ(gnss->unit, "m");
  ASSERT_TRUE(gnss->minimum.has_value());
  EXPECT_GT(*gnss->minimum, 0.0) << "a negative or zero sigma fails schema validation";
  const runtime::ParameterSpec* speed = schema.find("noise.speed_mps");
  ASSERT_NE(speed, nullptr);
  EXPECT_EQ(std::get<double>(*speed->default_value), 0.1);
  for (const char* key : {"noise.process_position_m_per_sqrt_s", "noise.process_yaw_rad_per_sqrt_s",
                          "noise.process_speed_mps_per_sqrt_s"}) {
    const runtime::ParameterSpec* spec = schema.find(key);
    ASSERT_NE(spec, nullptr) << key;
    EXPECT_EQ(spec->minimum, 0.0) << key;
  }
  const runtime::ParameterSpec* input = schema.find("prediction_input");
  ASSERT_NE(input, nullptr);
  EXPECT_EQ(std::get<std::string>(*input->default_value), "measured");
  EXPECT_EQ(input->choices, (std::vector<std::string>{"measured", "commanded"}));
  const runtime::ParameterSpec* traction = schema.find("traction");
  ASSERT_NE(traction, nullptr);
  EXPECT_EQ(std::get<std::string>(*traction->default_value), "estimated");
  EXPECT_EQ(traction->choices, (std::vector<std::string>{"estimated", "fixed"}));
  for (const char* key : {"bounds.traction_min", "bounds.traction_max", "initial.traction"}) {
    const runtime::ParameterSpec* spec = schema.find(key);
    ASSERT_NE(spec, nullptr) << key;
    EXPECT_EQ(spec->maximum, 1.0) << key;
  }
}

TEST(EkfEstimatorPlugin, RejectsTractionBoundsThatLeaveNoRoomAndAStartOutsideThem) {
  runtime::ParameterSet parameters = runtime::defaults(EkfEstimator::schema());
  parameters.set("bounds.traction_min", 0.8);
  parameters.set("bounds.traction_max", 0.6);
  EkfEstimator estimator;
  EXPECT_EQ(estimator.configure(parameters, context()).message(),
            "ekf: bounds.traction_min: 0.8 must be < bounds.traction_max = 0.6; "
            "initial.traction: 1.0 must lie in [bounds.traction_min, bounds.traction_max] = "
            "[0.8, 0.6]");
  // furrow check prints each issue at its key's file:line:col.
  const std::vector<runtime::ParameterIssue> issues = EkfEstimator::validate(parameters, context());
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].key, "bounds.traction_min");
  EXPECT_EQ(issues[1].key, "initial.traction");
  parameters.set("traction", std::string("learnt"));
  EXPECT_EQ(estimator.configure(parameters, context()).message(),
            "ekf: traction: \"learnt\" is not one of: \"estimated\", \"fixed\"");
}

TEST(EkfEstimatorPlugin, RejectsANegativeNoiseWithAMessageNamingKeyValueAndBound) {
  runtime::ParameterSet parameters = runtime::defaults(EkfEstimator::schema());
  parameters.set("noise.gnss_position_m", -0.03);
  parameters.set("noise.process_yaw_rad_per_sqrt_s", -1.0);
  EkfEstimator estimator;
  const runtime::Status status = estimator.configure(parameters, context());
  ASSERT_FALSE(status.is_ok());
  EXPECT_EQ(status.message(),
            "ekf: noise.gnss_position_m: value -0.03 is below the minimum 1e-06; "
            "noise.process_yaw_rad_per_sqrt_s: value -1 is below the minimum 0");
  EXPECT_EQ(estimator.filter(), nullptr);
}

TEST(EkfEstimatorPlugin, RejectsAnUnknownPredictionInputAndAValueOfAnotherType) {
  runtime::ParameterSet parameters = runtime::defaults(EkfEstimator::schema());
  parameters.set("prediction_input", std::string("predicted"));
  EkfEstimator estimator;
  EXPECT_EQ(estimator.configure(parameters, context()).message(),
            "ekf: prediction_input: \"predicted\" is not one of: \"measured\", \"commanded\"");

  runtime::ParameterSet mistyped = runtime::defaults(EkfEstimator::schema());
  mistyped.set("integration.rk4_substeps", 2.5);
  EXPECT_EQ(estimator.configure(mistyped, context()).message(),
            "ekf: integration.rk4_substeps: expected integer, got real");
}

TEST(EkfEstimatorPlugin, AbsentKeysTakeTheirDefaults) {
  runtime::ParameterSet partial;
  partial.set("traction", std::string("fixed"));
  EkfEstimator estimator;
  ASSERT_TRUE(estimator.configure(partial, context()).is_ok());
  EXPECT_EQ(estimator.filter()->options().rk4_substeps, 1);
  EXPECT_EQ(estimator.filter()->options().traction, TractionMode::fixed);
  EXPECT_EQ(estimator.filter()->options().gnss_position_std_m, 0.03);
}

TEST(EkfEstimatorPlugin, RejectsANonPositiveControlPeriod) {
  runtime::PluginContext zero_period = context();
  zero_period.period_s = 0.0;
  EkfEstimator estimator;
  EXPECT_EQ(estimator.configure(runtime::defaults(EkfEstimator::schema()), zero_period).message(),
            "ekf: the control period run.period_s = 0.0 s must be > 0 s");
}

TEST(EkfEstimatorPlugin, FeedbackPublishesTheCommonEstimateWithFixedTractionAndMeasuredBeta) {
  EkfEstimator estimator;
  runtime::ParameterSet parameters = runtime::defaults(EkfEstimator::schema());
  parameters.set("traction", std::string("fixed"));
  ASSERT_TRUE(estimator.configure(parameters, context()).is_ok());
  ASSERT_TRUE(estimator.activate().is_ok());
  const std::vector<std::string> names = estimator.diagnostic_names();
  ASSERT_EQ(names,
            (std::vector<std::string>{"rejected_gnss", "rejected_speed", "nis", "nis_speed",
                                      "gnss_used", "speed_used", "resets", "reinitialisations",
                                      "heading_std_rad", "traction_projections"}));

  testing::SyntheticVehicle vehicle(testing::SyntheticVehicleOptions{.seed = 71});
  runtime::Measurement no_fix = vehicle.measurement();
  no_fix.valid[model::output::xt] = false;
  runtime::Estimate estimate;
  const runtime::TickStatus waiting =
      estimator.feedback(no_fix, vehicle.previous_command(), estimate);
  EXPECT_EQ(waiting.code, runtime::TickCode::failed);
  EXPECT_EQ(waiting.message, "waiting for first GNSS fix");

  ASSERT_EQ(estimator.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).code,
            runtime::TickCode::ok);
  for (int step = 1; step <= 60; ++step) {
    vehicle.advance();
    ASSERT_TRUE(
        estimator.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).usable());
  }
  EXPECT_DOUBLE_EQ(estimate.time_s, vehicle.time_s());
  EXPECT_FALSE(estimate.traction_estimated);
  EXPECT_EQ(estimate.parameters,
            model::full_traction(vehicle.measurement().values(model::output::beta)));
  // 12 s in: the filter has converged to the GNSS level (see the dropout test's bound).
  EXPECT_LT(testing::position_error_m(estimate.state, vehicle.truth()), 0.08);

  std::vector<double> values(names.size(), -1.0);
  estimator.diagnostics(values);
  EXPECT_EQ(values[0], static_cast<double>(estimator.filter()->counters().rejected_gnss));
  EXPECT_EQ(values[2], estimator.filter()->counters().nis_gnss);
  EXPECT_GT(values[2], 0.0);
  EXPECT_EQ(values[4], 1.0);
  EXPECT_EQ(values[5], 1.0);
  EXPECT_EQ(values[6], 0.0);
  EXPECT_EQ(values[7], 0.0);
  // After 12 s of driving the heading is known to about 0.1 rad (measured 0.104; 0.5 at the
  // first fix, where the antenna baseline says little).
  EXPECT_DOUBLE_EQ(values[8], std::sqrt(estimator.filter()->covariance()(model::state::psit,
                                                                         model::state::psit)));
  EXPECT_GT(values[8], 0.0);
  EXPECT_LT(values[8], 0.2);
  EXPECT_EQ(values[9], 0.0);  // Fixed traction: nothing to project.

  // activate() starts over: the next fix initialises again.
  ASSERT_TRUE(estimator.activate().is_ok());
  EXPECT_FALSE(estimator.filter()->initialised());
  estimator.cleanup();
  EXPECT_EQ(estimator.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).message,
            "ekf not configured");
}

TEST(EkfEstimatorPlugin, CommandedPredictionInputIsSelectedByItsParameter) {
  runtime::ParameterSet parameters = runtime::defaults(EkfEstimator::schema());
  parameters.set("prediction_input", std::string("commanded"));
  parameters.set("integration.rk4_substeps", std::int64_t{3});
  parameters.set("gating.probability", 0.99);
  EkfEstimator estimator;
  ASSERT_TRUE(estimator.configure(parameters, context()).is_ok());
  EXPECT_EQ(estimator.filter()->options().prediction_input, PredictionInput::commanded);
  EXPECT_EQ(estimator.filter()->options().rk4_substeps, 3);
  EXPECT_NEAR(estimator.filter()->gnss_gate().threshold(), 13.277, 1e-3);  // chi2_4(0.99).
}

}  // namespace
}  // namespace furrow::ekf
