// ConfigDocument::validate and check_top_level: every error class with its exact location and
// message, all errors of a table at once, defaults filled in.
#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <string_view>

#include "config_test_support.hpp"

namespace furrow::runtime {
namespace {

using config_test::controller_schema;
using config_test::fixture;
using config_test::load_ok;
using config_test::texts;
using Strings = std::vector<std::string>;

constexpr std::array<std::string_view, 7> kCoreTables = {
    "run", "vehicle", "reference", "estimator", "controller", "hardware", "plugins"};

TEST(ConfigValidation, ValidTableYieldsEverySpecKeyWithDefaultsFilled) {
  const auto document = load_ok(fixture("valid.toml"));
  std::vector<ConfigError> errors;
  const ParameterSet values = document->validate("controller", controller_schema(), errors);
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors[0].to_string());

  EXPECT_EQ(values.values().size(), controller_schema().specs().size());
  // horizon_s = 4 is a TOML integer; a real parameter receives it as a double.
  ASSERT_TRUE(std::holds_alternative<double>(values.values().at("horizon_s")));
  EXPECT_EQ(values.real("horizon_s"), 4.0);
  EXPECT_EQ(values.reals("weights"), (std::vector<double>{1.0, 2.0, 0.5}));
  EXPECT_EQ(values.string("solver"), "ipopt");
  EXPECT_EQ(values.real("noise.position_m"), 0.02);
  // Defaults for everything the file leaves out, in the schema's types.
  EXPECT_EQ(values.integer("max_iterations"), 10);
  EXPECT_TRUE(values.boolean("warm_start"));
  EXPECT_EQ(values.real("noise.heading_rad"), 0.05);
  EXPECT_EQ(values.real("rate_limit_pct"), 10.0);
  EXPECT_TRUE(values.tables("phases").empty());
}

TEST(ConfigValidation, FourMistakesInOneFileAreReportedAtOnceInFileOrder) {
  const auto document = load_ok(fixture("four_mistakes.toml"));
  std::vector<ConfigError> errors;
  const ParameterSet values = document->validate("controller", controller_schema(), errors);
  const std::string file = fixture("four_mistakes.toml");
  EXPECT_EQ(texts(errors),
            (Strings{file + ":3:1: controller.horizon: unknown key; expected one of: horizon_s, "
                            "max_iterations, noise, phases, rate_limit_pct, solver, warm_start, "
                            "weights",
                     file + ":4:13: controller.horizon_s: expected real, got string",
                     file + ":5:18: controller.max_iterations: value 0 is below the minimum 1",
                     file + ":6:10: controller.solver: \"qpoases\" is not one of: \"rti\", "
                            "\"ipopt\""}));
  // Entries with errors hold their defaults.
  EXPECT_EQ(values.real("horizon_s"), 2.0);
  EXPECT_EQ(values.integer("max_iterations"), 10);
  EXPECT_EQ(values.string("solver"), "rti");
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[1].key_path, "controller.horizon_s");
  EXPECT_EQ(errors[1].where.line, 4);
  EXPECT_EQ(errors[1].where.column, 13);
  EXPECT_EQ(errors[1].message, "expected real, got string");
}

TEST(ConfigValidation, EachErrorClassHasItsExactMessageAndLocation) {
  const auto document = load_ok(fixture("every_class.toml"));
  std::vector<ConfigError> errors;
  document->validate("controller", controller_schema(), errors);
  const std::string file = fixture("every_class.toml");
  EXPECT_EQ(texts(errors),
            (Strings{
                file + ":2:13: controller.horizon_s: value 12.5 is out of range [0.5, 10]",
                file + ":3:18: controller.max_iterations: expected integer, got real",
                file + ":4:14: controller.warm_start: expected boolean, got integer",
                file + ":5:11: controller.weights: expected 3 elements, got 2",
                file + ":5:17: controller.weights[1]: value -2 is below the minimum 0",
                file + ":6:24: controller.noise.position_m: value -0.5 is below the minimum 0",
                file + ":6:44: controller.noise.heading_rad: value 0.1 is above the maximum 0.05",
                file + ":10:1: controller.phases[1].name: missing required key (string): phase "
                       "label",
                file + ":11:8: controller.phases[1].gain: value 1.5 is out of range [0, 1]",
                file + ":12:1: controller.phases[1].colour: unknown key; expected one of: gain, "
                       "name",
                file + ":15:8: controller.phases[2].gain: expected real, got string",
            }));
}

TEST(ConfigValidation, WrongShapesAndNonFiniteValuesAreTypeOrRangeErrors) {
  const auto document = load_ok(fixture("wrong_shapes.toml"));
  std::vector<ConfigError> errors;
  const ParameterSet values = document->validate("controller", controller_schema(), errors);
  const std::string file = fixture("wrong_shapes.toml");
  // A sub-table given as a value is one error, not one per key it should have held.
  EXPECT_EQ(texts(errors),
            (Strings{file + ":2:9: controller.noise: expected table, got integer",
                     file + ":3:10: controller.phases: expected array of tables, got table",
                     file + ":4:13: controller.horizon_s: expected real, got date/time",
                     file + ":5:15: controller.weights[1]: expected real, got string",
                     file + ":5:20: controller.weights[2]: expected real, got array",
                     file + ":6:18: controller.rate_limit_pct: value 50 is above the maximum 35"}));
  EXPECT_EQ(values.real("noise.heading_rad"), 0.05);
  EXPECT_FALSE(values.contains("noise.position_m"));  // Required, and its table was a number.

  ParameterSchema estimator;
  estimator.add({.key = "gain",
                 .type = ParameterType::real,
                 .default_value = 1.0,
                 .minimum = 0.0,
                 .maximum = 10.0});
  estimator.add({.key = "limit",
                 .type = ParameterType::real,
                 .default_value = 0.5,
                 .minimum = 0.0,
                 .maximum = 1.0});
  errors.clear();
  document->validate("estimator", estimator, errors);
  EXPECT_EQ(texts(errors),
            (Strings{file + ":8:8: estimator.gain: value nan is not a number",
                     file + ":9:9: estimator.limit: value inf is out of range [0, 1]"}));
}

TEST(ConfigValidation, MissingRequiredKeyPointsAtItsTable) {
  const auto document = load_ok(fixture("missing_required.toml"));
  std::vector<ConfigError> errors;
  const ParameterSet values = document->validate("controller", controller_schema(), errors);
  EXPECT_EQ(texts(errors),
            (Strings{fixture("missing_required.toml") +
                     ":2:1: controller.noise.position_m: missing required key (real, m): GNSS "
                     "position noise standard deviation"}));
  EXPECT_EQ(values.real("horizon_s"), 2.0);
  EXPECT_FALSE(values.contains("noise.position_m"));
}

TEST(ConfigValidation, AbsentTableReportsRequiredKeysAtTheNearestTableThatExists) {
  const auto document = load_ok(fixture("top_level.toml"));
  const std::string file = fixture("top_level.toml");
  std::vector<ConfigError> errors;
  // [controller] is misspelt in this file, so the table is absent: the file's 1:1.
  const ParameterSet values = document->validate("controller", controller_schema(), errors);
  EXPECT_EQ(texts(errors),
            (Strings{file + ":1:1: controller.noise.position_m: missing required key (real, m): "
                            "GNSS position noise standard deviation"}));
  EXPECT_EQ(values.values().size(), controller_schema().specs().size() - 1);

  ParameterSchema gain_only;
  gain_only.add({.key = "gain", .type = ParameterType::real, .doc = "gain"});
  errors.clear();
  document->validate("plugins.missing", gain_only, errors);
  // [plugins.fallback] at line 5 created the `plugins` table.
  EXPECT_EQ(texts(errors),
            (Strings{file + ":5:1: plugins.missing.gain: missing required key (real): gain"}));
}

TEST(ConfigValidation, DottedTableKeyWithReservedTypeKey) {
  const auto document = load_ok(fixture("top_level.toml"));
  ParameterSchema schema;
  schema.add({.key = "gain", .type = ParameterType::real, .default_value = 1.0});
  const std::array<std::string_view, 1> reserved = {"type"};
  std::vector<ConfigError> errors;
  const ParameterSet values = document->validate("plugins.fallback", schema, errors, reserved);
  EXPECT_EQ(texts(errors),
            (Strings{fixture("top_level.toml") +
                     ":8:1: plugins.fallback.extra: unknown key; expected one of: gain, type"}));
  EXPECT_EQ(values.real("gain"), 2.0);
  EXPECT_FALSE(values.contains("type"));
  EXPECT_EQ(document->string_at("plugins.fallback.type"), "lmpc");
}

TEST(ConfigValidation, TableKeyNamingAValueIsOneTypeErrorAndDefaultsAreStillFilled) {
  const auto document = load_ok(fixture("controller_not_table.toml"));
  std::vector<ConfigError> errors;
  const ParameterSet values = document->validate("controller", controller_schema(), errors);
  EXPECT_EQ(texts(errors), (Strings{fixture("controller_not_table.toml") +
                                    ":1:14: controller: expected table, got integer"}));
  EXPECT_EQ(values.real("horizon_s"), 2.0);
  EXPECT_EQ(values.string("solver"), "rti");
}

TEST(ConfigValidation, TableArrayElementsAreValidatedIntoParameterSets) {
  const auto document = load_ok(fixture("phases.toml"));
  std::vector<ConfigError> errors;
  const ParameterSet values = document->validate("controller", controller_schema(), errors);
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors[0].to_string());
  const auto& phases = values.tables("phases");
  ASSERT_EQ(phases.size(), 2u);
  EXPECT_EQ(phases[0].string("name"), "entry");
  EXPECT_EQ(phases[0].real("gain"), 1.0);  // Element default.
  EXPECT_EQ(phases[1].string("name"), "exit");
  EXPECT_EQ(phases[1].real("gain"), 0.25);
}

TEST(ConfigValidation, UnknownTopLevelTablesAreErrorsAndScenarioIsAlwaysAllowed) {
  const auto document = load_ok(fixture("top_level.toml"));
  std::vector<ConfigError> errors;
  document->check_top_level(kCoreTables, errors);
  EXPECT_EQ(texts(errors),
            (Strings{fixture("top_level.toml") +
                     ":3:2: controler: unknown key; expected one of: controller, estimator, "
                     "hardware, plugins, reference, run, scenario, vehicle"}));

  errors.clear();
  load_ok(fixture("include_main.toml"))->check_top_level(kCoreTables, errors);
  EXPECT_TRUE(errors.empty());
}

TEST(ConfigValidation, SchemaWithoutKeysSaysTheTableTakesNone) {
  const auto document = load_ok(fixture("top_level.toml"));
  std::vector<ConfigError> errors;
  document->validate("run", ParameterSchema{}, errors);
  EXPECT_EQ(texts(errors), (Strings{fixture("top_level.toml") +
                                    ":2:1: run.period_s: unknown key; this table takes no keys"}));
}

TEST(ConfigErrorText, OmitsLineAndColumnWhenUnknownAndKeyWhenEmpty) {
  ConfigError error;
  error.where.file = "a.toml";
  error.where.line = 3;
  error.where.column = 7;
  error.key_path = "run.seed";
  error.message = "expected integer, got real";
  EXPECT_EQ(error.to_string(), "a.toml:3:7: run.seed: expected integer, got real");
  error.where.column = 0;
  EXPECT_EQ(error.to_string(), "a.toml:3: run.seed: expected integer, got real");
  error.where.line = 0;
  EXPECT_EQ(error.to_string(), "a.toml: run.seed: expected integer, got real");
  error.key_path.clear();
  error.message = "cannot open config file";
  EXPECT_EQ(error.to_string(), "a.toml: cannot open config file");
}

}  // namespace
}  // namespace furrow::runtime
