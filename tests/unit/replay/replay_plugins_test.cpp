// The replay plugins' tick contract: recorded values at their recorded times, an empty field as
// an invalid measurement, degraded reads when no newer row exists, configure errors naming
// the key and the file's line.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "furrow/replay/replay_commands.hpp"
#include "furrow/replay/replay_estimates.hpp"
#include "furrow/replay/replay_hardware.hpp"
#include "replay_test_support.hpp"

namespace furrow::replay {
namespace {

using runtime::TickCode;

runtime::ParameterSet parameters_for(const std::filesystem::path& log) {
  runtime::ParameterSet parameters;
  parameters.set("log_path", log.string());
  return parameters;
}

runtime::PluginContext context_named(const std::string& name) {
  runtime::PluginContext context;
  context.instance_name = name;
  return context;
}

std::filesystem::path three_row_log() {
  return testing::write_log("three.csv", testing::log_header() + testing::log_row(0.0, 1.0) +
                                             testing::log_row(0.2, 2.0, false) +
                                             testing::log_row(0.4, 3.0));
}

TEST(ReplayHardware, ServesRecordedMeasurementsAtTheirTimesWithEmptyFieldsInvalid) {
  ReplayHardware hardware;
  ASSERT_TRUE(hardware.configure(parameters_for(three_row_log()), context_named("hardware")));
  ASSERT_TRUE(hardware.activate());
  runtime::Measurement measurement;
  ASSERT_EQ(hardware.read(0.0, measurement).code, TickCode::ok);
  EXPECT_TRUE(measurement.gnss_valid());
  EXPECT_EQ(measurement.values(model::output::xt), 1.0);
  ASSERT_EQ(hardware.read(0.2, measurement).code, TickCode::ok);
  EXPECT_EQ(measurement.time_s, 0.2);
  EXPECT_FALSE(measurement.gnss_valid());
  EXPECT_TRUE(measurement.valid[model::output::v]);
  EXPECT_EQ(measurement.values(model::output::hp), 2.0);
  std::array<double, 4> diagnostics{};
  hardware.diagnostics(diagnostics);
  EXPECT_EQ(diagnostics[0], 3.0);   // The served row is the file's line 3.
  EXPECT_EQ(diagnostics[3], 40.0);  // The command recorded on it.
  runtime::TruthSample truth;
  EXPECT_FALSE(hardware.truth(truth));  // This log has no true_* columns.
  EXPECT_EQ(hardware.write(runtime::Command{}).code, TickCode::ok);
}

TEST(ReplayHardware, ReadsPastTheEndAreDegradedAndBeforeTheStartFailed) {
  ReplayHardware hardware;
  ASSERT_TRUE(hardware.configure(parameters_for(three_row_log()), context_named("hardware")));
  ASSERT_TRUE(hardware.activate());
  runtime::Measurement measurement;
  EXPECT_EQ(hardware.read(-1.0, measurement).code, TickCode::failed);
  EXPECT_EQ(hardware.read(0.4, measurement).code, TickCode::ok);
  const runtime::TickStatus ended = hardware.read(0.6, measurement);
  EXPECT_EQ(ended.code, TickCode::degraded);
  EXPECT_EQ(ended.message, "replay: the recorded log has ended");
}

TEST(ReplayHardware, MalformedLogFailsConfigureWithKeyAndLine) {
  const std::filesystem::path log = testing::write_log(
      "malformed.csv", testing::log_header() + testing::log_row(0.0, 1.0) + "0.2,straight\n");
  ReplayHardware hardware;
  const runtime::Status status = hardware.configure(parameters_for(log), context_named("hardware"));
  ASSERT_FALSE(status);
  EXPECT_EQ(status.message(), "hardware.log_path: " + log.string() +
                                  ":3: expected 25 fields as in the header, got 2");
}

TEST(ReplayCommands, SendsTheRecordedCommand) {
  ReplayCommands controller;
  ASSERT_TRUE(controller.configure(parameters_for(three_row_log()), context_named("controller")));
  runtime::Estimate estimate;
  runtime::Command previous, command;
  const runtime::ControlRequest request{0.2, &estimate, nullptr, &previous};
  ASSERT_EQ(controller.feedback(request, command).code, TickCode::ok);
  EXPECT_EQ(command.input(model::input::delta_t), 0.1);
  EXPECT_EQ(command.input(model::input::delta_i), -0.2);
  EXPECT_EQ(command.input(model::input::hp), 40.0);
}

TEST(ReplayEstimates, PublishesTheRecordedEstimateAndKnowsItDidNotLearnTraction) {
  ReplayEstimates estimator;
  ASSERT_TRUE(estimator.configure(parameters_for(three_row_log()), context_named("estimator")));
  runtime::Measurement measurement;
  measurement.time_s = 0.4;
  runtime::Estimate estimate;
  ASSERT_EQ(estimator.feedback(measurement, runtime::Command{}, estimate).code, TickCode::ok);
  EXPECT_EQ(estimate.state(model::state::v), 3.0);
  EXPECT_EQ(estimate.parameters(model::param::mu), 1.0);
  EXPECT_FALSE(estimate.traction_estimated);  // mu = kappa = eta = 1 on every row.
}

}  // namespace
}  // namespace furrow::replay
