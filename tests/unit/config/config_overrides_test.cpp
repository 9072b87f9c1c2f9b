// `--set dotted.key=value` overrides: typed values, precedence over every file, locations on
// the command line, and malformed overrides.
#include <gtest/gtest.h>

#include "config_test_support.hpp"

namespace furrow::runtime {
namespace {

using config_test::controller_schema;
using config_test::fixture;
using config_test::load_ok;
using config_test::texts;
using Strings = std::vector<std::string>;

std::string location_text(const SourceLocation& where) {
  return where.file + ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
}

TEST(ConfigOverrides, ValuesAreReadAsTomlValuesAndOtherTextAsBareStrings) {
  const auto document = load_ok(
      fixture("valid.toml"),
      {"controller.horizon_s=2", "controller.weights = [0, 0.5, 3]", "controller.warm_start=false",
       "controller.solver=rti", "controller.max_iterations=3", "controller.noise.position_m=2.5",
       "run.label=\"quoted text\"", "run.note= two words "});
  std::vector<ConfigError> errors;
  const ParameterSet values = document->validate("controller", controller_schema(), errors);
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors[0].to_string());
  EXPECT_EQ(values.real("horizon_s"), 2.0);
  EXPECT_EQ(values.reals("weights"), (std::vector<double>{0.0, 0.5, 3.0}));
  EXPECT_FALSE(values.boolean("warm_start"));
  EXPECT_EQ(values.string("solver"), "rti");
  EXPECT_EQ(values.integer("max_iterations"), 3);
  EXPECT_EQ(values.real("noise.position_m"), 2.5);
  EXPECT_EQ(document->string_at("run.label"), "quoted text");
  EXPECT_EQ(document->string_at("run.note"), "two words");  // Not TOML: trimmed bare string.
}

TEST(ConfigOverrides, OverrideBeatsTheIncludingFileAndItsScenarios) {
  const auto document = load_ok(fixture("include_main.toml"),
                                {"run.duration_s=90", "run.period_s=0.05", "run.period_s=0.04"});
  ParameterSchema run;
  run.add({.key = "duration_s", .type = ParameterType::real, .default_value = 0.0});
  run.add({.key = "period_s", .type = ParameterType::real, .default_value = 0.2});
  run.add({.key = "reference_csv", .type = ParameterType::string, .default_value = std::string()});
  std::vector<ConfigError> errors;
  const ParameterSet values = document->validate("run", run, errors);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(values.real("duration_s"), 90.0);  // Over field.toml (60) and vehicle.toml (30).
  EXPECT_EQ(values.real("period_s"), 0.04);    // The later of two overrides wins.
  EXPECT_EQ(location_text(document->location_of("run.duration_s")), "<command line>:1:1");
  EXPECT_EQ(location_text(document->location_of("run.period_s")), "<command line>:3:1");
  EXPECT_EQ(location_text(document->location_of("run.reference_csv")),
            fixture("common/vehicle.toml") + ":7:1");
}

TEST(ConfigOverrides, ATableGivenWithSetExtendsTheExistingTableKeyByKey) {
  // 'run={period_s=0.05}' once replaced the whole [run] table: the files' other keys vanished.
  const auto document = load_ok(fixture("include_main.toml"), {"run={period_s=0.05}"});
  ParameterSchema run;
  run.add({.key = "duration_s", .type = ParameterType::real, .default_value = 0.0});
  run.add({.key = "period_s", .type = ParameterType::real, .default_value = 0.2});
  run.add({.key = "reference_csv", .type = ParameterType::string, .default_value = std::string()});
  std::vector<ConfigError> errors;
  const ParameterSet values = document->validate("run", run, errors);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(values.real("period_s"), 0.05);
  EXPECT_EQ(values.real("duration_s"), 60.0);  // field.toml's, kept.
  EXPECT_EQ(location_text(document->location_of("run.period_s")), "<command line>:1:6");
  EXPECT_EQ(location_text(document->location_of("run.reference_csv")),
            fixture("common/vehicle.toml") + ":7:1");
  // A value that is not a table still replaces: the last word is the override's.
  const auto replaced = load_ok(fixture("include_main.toml"), {"run={period_s=0.05}", "run=3"});
  EXPECT_FALSE(replaced->contains("run.duration_s"));
}

TEST(ConfigOverrides, ValidationErrorsPointAtTheOverrideAndTheColumnOfItsValue) {
  // Columns count from the start of each override: "controller.horizon_s=" is 21 characters.
  const auto document = load_ok(fixture("valid.toml"), {"run.x=1", "controller.horizon_s=abc",
                                                        "controller.weights=[1,-2,3]"});
  std::vector<ConfigError> errors;
  document->validate("controller", controller_schema(), errors);
  EXPECT_EQ(
      texts(errors),
      (Strings{"<command line>:2:22: controller.horizon_s: expected real, got string",
               "<command line>:3:23: controller.weights[1]: value -2 is below the minimum 0"}));
}

TEST(ConfigOverrides, OverrideCreatesTablesTheFilesDoNotHave) {
  const auto document = load_ok(fixture("valid.toml"), {"estimator.noise.gain = 0.5"});
  EXPECT_TRUE(document->contains("estimator.noise"));
  EXPECT_EQ(location_text(document->location_of("estimator.noise.gain")), "<command line>:1:1");
  EXPECT_EQ(document->directory_of("estimator.noise.gain"), std::filesystem::current_path());
}

TEST(ConfigOverrides, MalformedOverridesAreAllReportedAtOnce) {
  const ConfigLoadResult result = ConfigDocument::load(
      fixture("valid.toml"), {"no_equals_sign", "=5", "a..b=1", "ok.key=1", "bad key=1",
                              "controller.horizon_s.x=1", "scenario=other.toml", "a.b=\xff"});
  EXPECT_EQ(result.document, nullptr);
  EXPECT_EQ(
      texts(result.errors),
      (Strings{
          "<command line>:1:1: malformed override \"no_equals_sign\"; expected dotted.key=value",
          "<command line>:2:1: malformed override \"=5\"; expected dotted.key=value",
          "<command line>:3:1: malformed override \"a..b=1\"; expected dotted.key=value",
          "<command line>:5:1: malformed override \"bad key=1\"; expected dotted.key=value",
          "<command line>:6:1: controller.horizon_s.x: cannot set a key inside "
          "controller.horizon_s, which is integer, not a table",
          "<command line>:7:1: scenario: the scenario include cannot be overridden",
          "<command line>:8:5: a.b: override value is not valid UTF-8"}));
}

TEST(ConfigOverrides, OverridesNestedBeyondTheDepthLimitAreErrors) {
  std::string deep_key = "a";
  for (int i = 0; i < 200; ++i) deep_key += ".a";
  std::string deep_value = "{ x";
  for (int i = 0; i < 100000; ++i) deep_value += ".x";
  deep_value += " = 1 }";
  const ConfigLoadResult result =
      ConfigDocument::load(fixture("valid.toml"), {deep_key + "=1", "run.deep=" + deep_value});
  EXPECT_EQ(result.document, nullptr);
  ASSERT_EQ(result.errors.size(), 2u);
  EXPECT_EQ(result.errors[0].message, "override nested more than 128 levels deep");
  EXPECT_EQ(result.errors[1].to_string(),
            "<command line>:2:1: run.deep: override nested more than 128 levels deep");
}

}  // namespace
}  // namespace furrow::runtime
