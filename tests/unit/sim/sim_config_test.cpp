// The sim's parameters: a documented schema, the paper's defaults, and configure() errors that
// name the key and what is wrong.
#include "furrow/sim/sim_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "furrow/sim/simulated_vehicle.hpp"
#include "sim_test_support.hpp"

namespace furrow::sim {
namespace {

using runtime::ParameterSet;
using runtime::ParameterType;
using runtime::ParameterValue;
using testing::make_context;
using testing::table;

const testing::StraightLineReference kReference(0.0, 0.0, 0.0, 1.0);

std::string configure_error(const ParameterSet& parameters) {
  SimulatedVehicle vehicle;
  const runtime::Status status = vehicle.configure(parameters, make_context(kReference));
  return status.is_ok() ? std::string("<ok>") : status.message();
}

TEST(SimConfig, SchemaDeclaresEveryParameterWithTypeDefaultRangeAndDoc) {
  const runtime::ParameterSchema schema = sim_parameter_schema();
  std::set<std::string> keys;
  for (const auto& spec : schema.specs()) {
    keys.insert(spec.key);
    EXPECT_TRUE(spec.default_value.has_value()) << spec.key;
    EXPECT_FALSE(spec.doc.empty()) << spec.key;
    if (spec.type == ParameterType::real || spec.type == ParameterType::integer) {
      EXPECT_TRUE(spec.minimum && spec.maximum) << spec.key;
    }
    if (spec.type == ParameterType::table_array) {
      ASSERT_TRUE(spec.element_schema) << spec.key;
      for (const auto& element : spec.element_schema->specs()) {
        EXPECT_FALSE(element.doc.empty()) << spec.key << "." << element.key;
      }
    }
  }
  const std::set<std::string> expected = {"seed",
                                          "step_s",
                                          "initial_offset_lateral_m",
                                          "initial_heading_offset_rad",
                                          "initial_speed_mps",
                                          "actuators.tractor_steering.time_constant_s",
                                          "actuators.tractor_steering.rate_limit_rad_per_s",
                                          "actuators.tractor_steering.limit_rad",
                                          "actuators.trailer_steering.time_constant_s",
                                          "actuators.trailer_steering.rate_limit_rad_per_s",
                                          "actuators.trailer_steering.limit_rad",
                                          "actuators.hydrostat.time_constant_s",
                                          "actuators.hydrostat.rate_limit_pct_per_s",
                                          "traction.mode",
                                          "traction.mu",
                                          "traction.kappa",
                                          "traction.eta",
                                          "traction.steps",
                                          "traction.patches",
                                          "traction.patch_transition_m",
                                          "noise.position_m",
                                          "noise.speed_mps",
                                          "noise.tractor_steering_rad",
                                          "noise.trailer_steering_rad",
                                          "noise.hydrostat_pct",
                                          "noise.drawbar_angle_rad",
                                          "gnss.dropouts",
                                          "gnss.outliers",
                                          "faults.sensors",
                                          "faults.io_failures",
                                          "faults.io_latency",
                                          "faults.actuators",
                                          "faults.traction_losses"};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(schema.find("traction.mode")->choices,
            (std::vector<std::string>{"constant", "steps", "patches"}));
}

TEST(SimConfig, DefaultsAreThePapersSigmasAndTheDocumentedActuators) {
  SimSettings settings;
  const runtime::Status status = read_sim_settings(ParameterSet{}, settings);
  ASSERT_TRUE(status.is_ok()) << status.message();
  EXPECT_FALSE(settings.seed.has_value());
  EXPECT_EQ(settings.step_s, 0.01);
  EXPECT_EQ(settings.noise.position_m, 0.03);
  EXPECT_EQ(settings.noise.speed_mps, 0.1);
  EXPECT_EQ(settings.noise.tractor_steering_rad, 0.0175);
  EXPECT_EQ(settings.noise.trailer_steering_rad, 0.0175);
  EXPECT_EQ(settings.noise.drawbar_angle_rad, 0.0175);
  EXPECT_EQ(settings.noise.hydrostat_pct, 3.0);
  EXPECT_EQ(settings.actuators.tractor_steering.time_constant_s, 0.3);
  EXPECT_EQ(settings.actuators.tractor_steering.rate_limit_per_s, 0.5);
  EXPECT_DOUBLE_EQ(settings.actuators.tractor_steering.maximum, 35.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(settings.actuators.tractor_steering.minimum, -35.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(settings.actuators.trailer_steering.maximum, 25.0 * M_PI / 180.0);
  EXPECT_EQ(settings.actuators.hydrostat.time_constant_s, 0.2);
  EXPECT_EQ(settings.actuators.hydrostat.rate_limit_per_s, 50.0);
  EXPECT_EQ(settings.actuators.hydrostat.minimum, 0.0);
  EXPECT_EQ(settings.actuators.hydrostat.maximum, 100.0);
  EXPECT_EQ(settings.traction.mode, TractionMode::constant);
  EXPECT_EQ(settings.traction.base.mu, 1.0);
  EXPECT_EQ(settings.traction.patch_transition_m, 1.0);
  EXPECT_TRUE(settings.gnss_dropouts.empty());
  EXPECT_TRUE(settings.gnss_outliers.empty());
}

TEST(SimConfig, ReadsStepsPatchesAndGnssWindows) {
  ParameterSet parameters;
  parameters.set("seed", std::int64_t{12});
  parameters.set("traction.mode", std::string("patches"));
  parameters.set("traction.patches",
                 std::vector<ParameterSet>{table({{"shape", std::string("circle")},
                                                  {"center_x_m", 4.0},
                                                  {"center_y_m", -2.0},
                                                  {"radius_m", 3.0},
                                                  {"mu", 0.5},
                                                  {"kappa", 0.6},
                                                  {"eta", 0.7}})});
  parameters.set("gnss.outliers",
                 std::vector<ParameterSet>{
                     table({{"start_s", 5.0}, {"duration_s", 2.0}, {"offset_m", -1.5}})});
  SimSettings settings;
  ASSERT_TRUE(read_sim_settings(parameters, settings).is_ok());
  EXPECT_EQ(settings.seed, std::optional<std::uint64_t>(12));
  ASSERT_EQ(settings.traction.patches.size(), 1u);
  const TractionPatch& patch = settings.traction.patches[0];
  EXPECT_EQ(patch.shape, TractionPatch::Shape::circle);
  EXPECT_EQ(patch.center_x_m, 4.0);
  EXPECT_EQ(patch.radius_m, 3.0);
  EXPECT_EQ(patch.values.kappa, 0.6);
  ASSERT_EQ(settings.gnss_outliers.size(), 1u);
  EXPECT_EQ(settings.gnss_outliers[0].window.start_s, 5.0);
  EXPECT_EQ(settings.gnss_outliers[0].window.duration_s, 2.0);
  EXPECT_EQ(settings.gnss_outliers[0].offset_m, -1.5);
}

TEST(SimConfig, RejectsUnknownKeysAndValuesOutOfRange) {
  EXPECT_EQ(configure_error(table({{"noise.positon_m", 0.1}})),
            "noise.positon_m: unknown key; expected one of: drawbar_angle_rad, hydrostat_pct, "
            "position_m, speed_mps, tractor_steering_rad, trailer_steering_rad");
  EXPECT_EQ(configure_error(table({{"traction.mu", 1.5}})),
            "traction.mu: value 1.5 is out of range [0, 1]");
  EXPECT_EQ(configure_error(table({{"step_s", 0.0}})),
            "step_s: value 0 is out of range [1e-04, 0.1]");
  EXPECT_EQ(configure_error(table({{"seed", 1.5}})), "seed: expected integer, got real");
}

TEST(SimConfig, ReportsEveryErrorOfTheTableAtOnce) {
  // The schema's refusals first, all of them; the relations are checked on a set that passed.
  EXPECT_EQ(configure_error(
                table({{"step_s", 0.05},
                       {"actuators.hydrostat.time_constant_s", 0.02},
                       {"gnss.dropouts",
                        std::vector<ParameterSet>{table({{"start_s", 1.0}, {"length_s", 2.0}})}}})),
            "gnss.dropouts[0].duration_s: missing required key (real, s): Length of the window; it "
            "ends (exclusive) at start_s + duration_s.; "
            "gnss.dropouts[0].length_s: unknown key; expected one of: duration_s, start_s");
  EXPECT_EQ(configure_error(table({{"step_s", 0.05},
                                   {"actuators.hydrostat.time_constant_s", 0.02},
                                   {"actuators.tractor_steering.time_constant_s", 0.01}})),
            "actuators.tractor_steering.time_constant_s: 0.01 must be at least step_s (0.05); "
            "actuators.hydrostat.time_constant_s: 0.02 must be at least step_s (0.05)");
}

TEST(SimConfig, RejectsTractionStepsThatAreNotInTimeOrder) {
  ParameterSet parameters;
  parameters.set("traction.mode", std::string("steps"));
  parameters.set("traction.steps",
                 std::vector<ParameterSet>{
                     table({{"start_s", 4.0}, {"mu", 0.5}, {"kappa", 0.5}, {"eta", 0.5}}),
                     table({{"start_s", 4.0}, {"mu", 0.6}, {"kappa", 0.5}, {"eta", 0.5}})});
  EXPECT_EQ(configure_error(parameters),
            "traction.steps[1].start_s: must be later than the previous step's start_s");
}

TEST(SimConfig, RejectsAModeWithoutItsDataAndDataWithoutItsMode) {
  EXPECT_EQ(configure_error(table({{"traction.mode", std::string("steps")}})),
            "traction.steps: traction.mode is \"steps\" but no step is given");
  const ParameterSet patch = table({{"x_min_m", 0.0},
                                    {"x_max_m", 1.0},
                                    {"y_min_m", 0.0},
                                    {"y_max_m", 1.0},
                                    {"mu", 0.5},
                                    {"kappa", 0.5},
                                    {"eta", 0.5}});
  EXPECT_EQ(configure_error(table({{"traction.patches", std::vector<ParameterSet>{patch}}})),
            "traction.patches: given but traction.mode is \"constant\"");
}

TEST(SimConfig, RejectsEmptyPatchShapes) {
  ParameterSet parameters;
  parameters.set("traction.mode", std::string("patches"));
  parameters.set(
      "traction.patches",
      std::vector<ParameterSet>{
          table({{"x_min_m", 3.0},
                 {"x_max_m", 3.0},
                 {"y_min_m", 0.0},
                 {"y_max_m", 1.0},
                 {"mu", 0.5},
                 {"kappa", 0.5},
                 {"eta", 0.5}}),
          table({{"shape", std::string("circle")}, {"mu", 0.5}, {"kappa", 0.5}, {"eta", 0.5}})});
  EXPECT_EQ(configure_error(parameters),
            "traction.patches[0].x_max_m: a rectangle needs x_max_m > x_min_m; "
            "traction.patches[1].radius_m: a circle needs radius_m > 0");
}

TEST(SimConfig, NeedsAReferenceAndAPhysicalVehicle) {
  SimulatedVehicle vehicle;
  runtime::PluginContext context;
  EXPECT_EQ(vehicle.configure(ParameterSet{}, context).message(),
            "the sim plugin needs the run's reference to place the vehicle at its start, and the "
            "context has none");
  context = make_context(kReference);
  context.vehicle.hitch_offset_m = -1.1;
  EXPECT_EQ(vehicle.configure(ParameterSet{}, context).message(),
            "vehicle.hitch_offset_m must be finite and > 0, got -1.100000");
  EXPECT_EQ(vehicle.activate().message(), "activate() before a successful configure()");
}

}  // namespace
}  // namespace furrow::sim
