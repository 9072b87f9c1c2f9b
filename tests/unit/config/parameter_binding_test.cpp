// ParameterBinding: one declaration per parameter gives the schema (defaults from the struct's
// initialisers, ranges, choices, units, docs), the defaults, the checks of a parameter set with
// each issue at its key, and the typed reading into the plugin's own struct.
#include "furrow/runtime/parameter_binding.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

namespace furrow::runtime {
namespace {

enum class Mode { fast, exact };

struct Lag {
  double time_constant_s = 0.3;
};

struct Options {
  double horizon_s = 3.0;
  int steps = 2;
  bool gated = true;
  std::string solver = "riccati_ipm";
  std::string record_file;
  Mode mode = Mode::exact;
  std::array<double, 3> weights{1.0, 2.0, 3.0};
  Lag lag;
};

const ParameterBinding<Options>& binding() {
  static const ParameterBinding<Options> bound = [] {
    ParameterBinding<Options> b;
    b.real("horizon_s", &Options::horizon_s, {0.1, 60.0}, "s", "window length");
    b.integer("integration.steps", &Options::steps, {1.0, 64.0}, "RK4 steps per period");
    b.boolean("gating.enabled", &Options::gated, "gate the fixes");
    b.text("qp.solver", &Options::solver, {"riccati_ipm", "sparse_ipm"}, "QP backend");
    b.text("qp.record_file", &Options::record_file, {}, "where the QPs go");
    b.choice("mode", &Options::mode, {{"fast", Mode::fast}, {"exact", Mode::exact}}, "speed");
    b.reals("weights", &Options::weights, {.minimum = 0.0}, "", "diagonal weights");
    b.real(
        "lag.time_constant_s", [](auto& o) -> auto& { return o.lag.time_constant_s; },
        {.minimum = 0.0}, "s", "actuator lag");
    return b;
  }();
  return bound;
}

TEST(ParameterBinding, SchemaTakesEachDefaultFromTheStructAndKeepsRangeUnitAndDoc) {
  const ParameterSchema& schema = binding().schema();
  ASSERT_EQ(schema.specs().size(), 8u);
  const ParameterSpec* horizon = schema.find("horizon_s");
  ASSERT_NE(horizon, nullptr);
  EXPECT_EQ(horizon->type, ParameterType::real);
  EXPECT_EQ(std::get<double>(*horizon->default_value), 3.0);
  EXPECT_EQ(horizon->minimum, 0.1);
  EXPECT_EQ(horizon->maximum, 60.0);
  EXPECT_EQ(horizon->unit, "s");
  EXPECT_EQ(horizon->doc, "window length");
  const ParameterSpec* steps = schema.find("integration.steps");
  ASSERT_NE(steps, nullptr);
  EXPECT_EQ(std::get<std::int64_t>(*steps->default_value), 2);
  const ParameterSpec* mode = schema.find("mode");
  ASSERT_NE(mode, nullptr);
  EXPECT_EQ(std::get<std::string>(*mode->default_value), "exact");
  EXPECT_EQ(mode->choices, (std::vector<std::string>{"fast", "exact"}));
  const ParameterSpec* weights = schema.find("weights");
  ASSERT_NE(weights, nullptr);
  EXPECT_EQ(weights->array_size, 3u);
  EXPECT_EQ(std::get<std::vector<double>>(*weights->default_value),
            (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_TRUE(schema.find("qp.record_file")->choices.empty());
}

TEST(ParameterBinding, DefaultsReadBackAsTheDefaultStruct) {
  const ParameterSet defaults = binding().defaults();
  EXPECT_EQ(defaults.real("lag.time_constant_s"), 0.3);
  EXPECT_EQ(defaults.string("qp.solver"), "riccati_ipm");
  Options read;
  read.horizon_s = -7.0;  // Overwritten: every bound member is read.
  read.mode = Mode::fast;
  EXPECT_TRUE(binding().read(defaults, read).empty());
  EXPECT_EQ(read.horizon_s, 3.0);
  EXPECT_EQ(read.mode, Mode::exact);
  // The empty set reads the same: absent keys take their defaults.
  Options from_empty;
  from_empty.steps = 9;
  EXPECT_TRUE(binding().read(ParameterSet{}, from_empty).empty());
  EXPECT_EQ(from_empty.steps, 2);
}

TEST(ParameterBinding, ReadsEveryKindIntoItsMember) {
  ParameterSet parameters;
  parameters.set("horizon_s", std::int64_t{4});  // An integer where a real is declared.
  parameters.set("integration.steps", std::int64_t{5});
  parameters.set("gating.enabled", false);
  parameters.set("qp.solver", std::string("sparse_ipm"));
  parameters.set("qp.record_file", std::string("qps.bin"));
  parameters.set("mode", std::string("fast"));
  parameters.set("weights", std::vector<double>{0.5, 0.0, 9.0});
  parameters.set("lag.time_constant_s", 0.05);
  Options read;
  ASSERT_TRUE(binding().read(parameters, read).empty());
  EXPECT_EQ(read.horizon_s, 4.0);
  EXPECT_EQ(read.steps, 5);
  EXPECT_FALSE(read.gated);
  EXPECT_EQ(read.solver, "sparse_ipm");
  EXPECT_EQ(read.record_file, "qps.bin");
  EXPECT_EQ(read.mode, Mode::fast);
  EXPECT_EQ(read.weights, (std::array<double, 3>{0.5, 0.0, 9.0}));
  EXPECT_EQ(read.lag.time_constant_s, 0.05);
  // write() is read()'s inverse.
  Options again;
  ASSERT_TRUE(binding().read(binding().write(read), again).empty());
  EXPECT_EQ(again.mode, Mode::fast);
  EXPECT_EQ(again.weights, read.weights);
}

TEST(ParameterBinding, ABadValueIsRefusedAtItsKeyInTheLoadersWordingAndLeavesTheStruct) {
  ParameterSet parameters;
  parameters.set("horizon_s", 100.0);
  parameters.set("integration.steps", 2.5);
  parameters.set("mode", std::string("slow"));
  parameters.set("weights", std::vector<double>{1.0, -1.0});
  parameters.set("lag.time_constant_s", -0.1);
  Options read;
  read.horizon_s = 7.0;
  const std::vector<ParameterIssue> issues = binding().read(parameters, read);
  ASSERT_EQ(issues.size(), 6u);
  EXPECT_EQ(issues[0].key, "horizon_s");
  EXPECT_EQ(issues[0].message, "value 100 is out of range [0.1, 60]");
  EXPECT_EQ(issues[1].key, "integration.steps");
  EXPECT_EQ(issues[1].message, "expected integer, got real");
  EXPECT_EQ(issues[2].key, "lag.time_constant_s");
  EXPECT_EQ(issues[2].message, "value -0.1 is below the minimum 0");
  EXPECT_EQ(issues[3].key, "mode");
  EXPECT_EQ(issues[3].message, "\"slow\" is not one of: \"fast\", \"exact\"");
  EXPECT_EQ(issues[4].key, "weights");
  EXPECT_EQ(issues[4].message, "expected 3 elements, got 2");
  EXPECT_EQ(issues[5].key, "weights[1]");
  EXPECT_EQ(issues[5].message, "value -1 is below the minimum 0");
  EXPECT_EQ(read.horizon_s, 7.0);
}

// read_checked: the relations between keys see the values read, and the struct is set only when
// neither the schema nor the relations find an issue.
TEST(ParameterBinding, ReadCheckedSetsTheStructOnlyWhenTheRelationsPassToo) {
  ParameterSet parameters;
  parameters.set("horizon_s", 0.5);
  parameters.set("integration.steps", std::int64_t{8});
  const auto steps_within_horizon = [](const Options& o) {
    std::vector<ParameterIssue> issues;
    if (o.steps > o.horizon_s * 10.0) issues.push_back({"integration.steps", "too many"});
    return issues;
  };
  Options kept;
  kept.horizon_s = 7.0;
  const std::vector<ParameterIssue> refused =
      binding().read_checked(parameters, kept, steps_within_horizon);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].key, "integration.steps");
  EXPECT_EQ(kept.horizon_s, 7.0);  // Untouched.
  parameters.set("integration.steps", std::int64_t{4});
  ASSERT_TRUE(binding().read_checked(parameters, kept, steps_within_horizon).empty());
  EXPECT_EQ(kept.horizon_s, 0.5);
  EXPECT_EQ(kept.steps, 4);
  EXPECT_EQ(kept.solver, "riccati_ipm");  // An absent key: its default.
}

TEST(ParameterBinding, AnUndeclaredKeyIsRefusedWithTheKeysBesideIt) {
  ParameterSet parameters;
  parameters.set("qp.solvr", std::string("sparse_ipm"));
  Options read;
  const std::vector<ParameterIssue> issues = binding().read(parameters, read);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].key, "qp.solvr");
  EXPECT_EQ(issues[0].message, "unknown key; expected one of: record_file, solver");
}

TEST(ParameterBinding, IssuesChecksAStructBuiltInCodeAgainstTheSameRanges) {
  Options options;
  EXPECT_TRUE(binding().issues(options).empty());
  options.steps = 65;
  const std::vector<ParameterIssue> issues = binding().issues(options);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].key, "integration.steps");
  EXPECT_EQ(issues[0].message, "value 65 is out of range [1, 64]");
}

TEST(ParameterBinding, ADefaultOutsideItsChoicesIsADeclarationError) {
  Options odd;
  odd.mode = static_cast<Mode>(7);
  ParameterBinding<Options> b(odd);
  EXPECT_THROW(
      b.choice("mode", &Options::mode, {{"fast", Mode::fast}, {"exact", Mode::exact}}, "speed"),
      std::invalid_argument);
}

TEST(ParameterChecks, DefaultsFillOnlyAbsentKeysAndRequiredKeysMustBeGiven) {
  ParameterSchema schema;
  schema.add({.key = "gain",
              .type = ParameterType::real,
              .default_value = std::int64_t{2},
              .doc = "a gain"});
  schema.add(
      {.key = "name", .type = ParameterType::string, .default_value = std::nullopt, .doc = "who"});
  const ParameterSet defaults_only = defaults(schema);
  EXPECT_EQ(std::get<double>(defaults_only.values().at("gain")), 2.0);  // Integer default: real.
  EXPECT_FALSE(defaults_only.contains("name"));
  const std::vector<ParameterIssue> issues = parameter_issues(schema, ParameterSet{});
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].key, "name");
  EXPECT_EQ(issues[0].message, "missing required key (string): who");
  ParameterSet given;
  given.set("name", std::string("x"));
  given.set("gain", 5.0);
  EXPECT_TRUE(parameter_issues(schema, given).empty());
  EXPECT_EQ(with_defaults(schema, given).real("gain"), 5.0);
}

TEST(ParameterChecks, ArrayOfTablesElementsAreCheckedAtTheirIndexedKeys) {
  auto element = std::make_shared<ParameterSchema>();
  element->add({.key = "start_s",
                .type = ParameterType::real,
                .default_value = std::nullopt,
                .minimum = 0.0,
                .doc = "start"});
  ParameterSchema schema;
  schema.add({.key = "windows",
              .type = ParameterType::table_array,
              .default_value = std::vector<ParameterSet>{},
              .doc = "windows",
              .element_schema = element});
  ParameterSet good;
  good.set("start_s", 1.0);
  ParameterSet bad;
  bad.set("start_s", -1.0);
  bad.set("length_s", 2.0);
  ParameterSet parameters;
  parameters.set("windows", std::vector<ParameterSet>{good, bad});
  const std::vector<ParameterIssue> issues = parameter_issues(schema, parameters);
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].key, "windows[1].length_s");
  EXPECT_EQ(issues[0].message, "unknown key; expected one of: start_s");
  EXPECT_EQ(issues[1].key, "windows[1].start_s");
  EXPECT_EQ(issues[1].message, "value -1 is below the minimum 0");
  // Negative control: the good element alone passes.
  parameters.set("windows", std::vector<ParameterSet>{good});
  EXPECT_TRUE(parameter_issues(schema, parameters).empty());
}

}  // namespace
}  // namespace furrow::runtime
