// ConfigDocument::load: scenario includes (merge, precedence, locations, cycles), parse and
// file errors, accessors, the merged TOML text, and robustness against hostile input.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <random>
#include <string>

#include "config_test_support.hpp"

namespace furrow::runtime {
namespace {

using config_test::controller_schema;
using config_test::data_dir;
using config_test::fixture;
using config_test::load_ok;
using config_test::texts;
using config_test::write_temp;
using Strings = std::vector<std::string>;

std::string location_text(const SourceLocation& where) {
  return where.file + ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
}

TEST(ConfigLoading, MissingFileIsOneErrorNamingThePath) {
  const std::string file = fixture("does_not_exist.toml");
  const ConfigLoadResult result = ConfigDocument::load(file);
  EXPECT_EQ(result.document, nullptr);
  EXPECT_EQ(texts(result.errors), (Strings{file + ": cannot open config file"}));

  const ConfigLoadResult directory = ConfigDocument::load(data_dir());
  EXPECT_EQ(texts(directory.errors),
            (Strings{data_dir().string() + ": cannot open config file (it is a directory)"}));
}

TEST(ConfigLoading, FifosAndDevicesAreRefusedWithoutBeingOpened) {
  // Opening a FIFO blocks until a writer comes (`furrow check` hung on one); /dev/zero never ends.
  const std::string fifo = write_temp("fifo-placeholder", "");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(texts(ConfigDocument::load(fifo).errors),
            (Strings{fifo + ": cannot open config file (not a regular file: a FIFO, socket or "
                            "device)"}));
  const std::string including =
      write_temp("includes-fifo.toml", "scenario = \"fifo-placeholder\"\n");
  EXPECT_EQ(texts(ConfigDocument::load(including).errors),
            (Strings{including + ":1:12: scenario: cannot open scenario file \"" + fifo +
                     "\" (not a regular file: a FIFO, socket or device)"}));
  std::filesystem::remove(fifo);
  if (std::filesystem::exists("/dev/zero")) {
    EXPECT_EQ(texts(ConfigDocument::load("/dev/zero").errors),
              (Strings{"/dev/zero: cannot open config file (not a regular file: a FIFO, socket "
                       "or device)"}));
  }
}

TEST(ConfigLoading, ParseErrorNamesFileLineAndColumn) {
  const std::string file = fixture("parse_error.toml");
  const ConfigLoadResult result = ConfigDocument::load(file);
  EXPECT_EQ(result.document, nullptr);
  ASSERT_EQ(result.errors.size(), 1u);
  // Line 3 is `solver = "rti` and the string runs into the line end at column 14; the
  // description after "parse error: " is the parser's own.
  EXPECT_EQ(location_text(result.errors[0].where), file + ":3:14");
  EXPECT_EQ(result.errors[0].key_path, "");
  EXPECT_EQ(result.errors[0].message.rfind("parse error: ", 0), 0u) << result.errors[0].message;
  EXPECT_EQ(result.errors[0].to_string().rfind(file + ":3:14: parse error: ", 0), 0u);
}

TEST(ConfigLoading, ParseErrorInAScenarioPointsIntoTheScenarioFile) {
  const ConfigLoadResult result = ConfigDocument::load(fixture("include_parse_error.toml"));
  EXPECT_EQ(result.document, nullptr);
  ASSERT_EQ(result.errors.size(), 1u);
  EXPECT_EQ(location_text(result.errors[0].where), fixture("parse_error.toml") + ":3:14");
}

TEST(ConfigLoading, IncludingFileOverridesItsScenarioKeyByKeyAndTablesMerge) {
  const auto document = load_ok(fixture("include_main.toml"));
  ASSERT_NE(document, nullptr);
  const std::string main = fixture("include_main.toml");
  const std::string field = fixture("scenarios/field.toml");
  const std::string common = fixture("common/vehicle.toml");
  EXPECT_EQ(document->files(), (Strings{main, field, common}));

  // Each value keeps the location of the file that defined it.
  EXPECT_EQ(location_text(document->location_of("controller.horizon_s")), main + ":4:1");
  EXPECT_EQ(location_text(document->location_of("controller.solver")), field + ":5:1");
  EXPECT_EQ(location_text(document->location_of("run.duration_s")), field + ":9:1");
  EXPECT_EQ(location_text(document->location_of("run.period_s")), main + ":7:1");
  EXPECT_EQ(location_text(document->location_of("vehicle.trailer_length_m")), common + ":3:1");
  EXPECT_EQ(location_text(document->location_of("no.such.key")), main + ":1:1");
  EXPECT_EQ(location_text(document->location_of("")), main + ":1:1");

  // The scenario include itself is consumed, not part of the merged document.
  EXPECT_FALSE(document->contains("scenario"));
  EXPECT_TRUE(document->contains("vehicle"));
  EXPECT_TRUE(document->contains("run.reference_csv"));
  EXPECT_FALSE(document->contains("run.reference_csv.x"));
  EXPECT_EQ(document->string_at("controller.solver"), "rti");
  EXPECT_EQ(document->string_at("controller.horizon_s"), std::nullopt);  // A real, not a string.
  EXPECT_EQ(document->string_at("controller.absent"), std::nullopt);

  std::vector<ConfigError> errors;
  ParameterSchema run;
  run.add({.key = "duration_s", .type = ParameterType::real, .default_value = 0.0});
  run.add({.key = "period_s", .type = ParameterType::real, .default_value = 0.2});
  run.add({.key = "reference_csv", .type = ParameterType::string, .default_value = std::string()});
  const ParameterSet values = document->validate("run", run, errors);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(values.real("duration_s"), 60.0);  // field.toml beats common/vehicle.toml
  EXPECT_EQ(values.real("period_s"), 0.1);     // include_main.toml beats common/vehicle.toml
}

TEST(ConfigLoading, ValidationErrorsPointIntoTheFileThatDefinedEachValue) {
  const auto document = load_ok(fixture("include_main.toml"));
  std::vector<ConfigError> errors;
  document->validate("controller", controller_schema(), errors);
  EXPECT_EQ(texts(errors),
            (Strings{fixture("include_main.toml") +
                         ":4:13: controller.horizon_s: value 20 is out of range [0.5, 10]",
                     fixture("scenarios/field.toml") +
                         ":6:18: controller.max_iterations: value -4 is below the minimum 1"}));
}

TEST(ConfigLoading, RelativePathsResolveAgainstTheFileThatDefinedThem) {
  const auto document = load_ok(fixture("include_main.toml"));
  EXPECT_EQ(document->directory_of("run.reference_csv"), data_dir() / "common");
  EXPECT_EQ(document->directory_of("controller.max_iterations"), data_dir() / "scenarios");
  EXPECT_EQ(document->directory_of("controller.weights"), data_dir());
}

TEST(ConfigLoading, IncludeCycleIsAnErrorNamingEveryFile) {
  const std::string a = fixture("cycle_a.toml");
  const std::string b = fixture("cycle_b.toml");
  const ConfigLoadResult result = ConfigDocument::load(a);
  EXPECT_EQ(result.document, nullptr);
  EXPECT_EQ(texts(result.errors), (Strings{b + ":2:12: scenario: scenario include cycle: " + a +
                                           " -> " + b + " -> " + a}));

  const std::string self = fixture("cycle_self.toml");
  EXPECT_EQ(texts(ConfigDocument::load(self).errors),
            (Strings{self + ":1:12: scenario: scenario include cycle: " + self + " -> " + self}));
}

TEST(ConfigLoading, MissingScenarioPointsAtTheIncludingLine) {
  const ConfigLoadResult result = ConfigDocument::load(fixture("missing_scenario.toml"));
  EXPECT_EQ(result.document, nullptr);
  EXPECT_EQ(texts(result.errors), (Strings{fixture("missing_scenario.toml") +
                                           ":2:12: scenario: cannot open scenario file \"" +
                                           fixture("scenarios/absent.toml") + "\""}));
}

TEST(ConfigLoading, ScenarioMustBeAString) {
  const std::string file = write_temp("scenario_number.toml", "\n\nscenario = 3\n");
  EXPECT_EQ(texts(ConfigDocument::load(file).errors),
            (Strings{file + ":3:12: scenario: expected string, got integer"}));
}

TEST(ConfigLoading, MergedDocumentAsTomlLoadsBackToTheSameValues) {
  const auto document = load_ok(fixture("include_main.toml"), {"run.label=field trial"});
  const std::string text = document->to_toml();
  EXPECT_NE(text.find("# --set run.label=field trial"), std::string::npos);
  EXPECT_EQ(text.find("scenario ="), std::string::npos);
  // Reals in their shortest round-trip form, integers stay integers, document order kept.
  EXPECT_NE(text.find("\nperiod_s = 0.1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nhorizon_s = 20.0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nweights = [1, 1, 1]\n"), std::string::npos) << text;
  // The deepest scenario's tables come first ([vehicle], [run] in common/vehicle.toml), then
  // those a later file added ([controller] in field.toml).
  EXPECT_LT(text.find("[vehicle]"), text.find("[run]"));
  EXPECT_LT(text.find("[run]"), text.find("[controller]"));
  const auto reloaded = load_ok(write_temp("merged.toml", text));
  ASSERT_NE(reloaded, nullptr);
  EXPECT_EQ(reloaded->string_at("run.label"), "field trial");
  EXPECT_EQ(reloaded->string_at("run.reference_csv"), "paths/figure8.csv");
  std::vector<ConfigError> errors;
  const ParameterSet original = document->validate("controller", controller_schema(), errors);
  const ParameterSet again = reloaded->validate("controller", controller_schema(), errors);
  ASSERT_EQ(original.values().size(), again.values().size());
  for (const auto& [key, value] : original.values()) {
    ASSERT_TRUE(again.contains(key)) << key;
    EXPECT_EQ(to_toml_text(value), to_toml_text(again.values().at(key))) << key;
  }
  EXPECT_EQ(original.real("noise.position_m"), 0.05);
}

TEST(ConfigLoading, EmptyFileIsAnEmptyDocument) {
  const auto document = load_ok(write_temp("empty.toml", ""));
  ASSERT_NE(document, nullptr);
  std::vector<ConfigError> errors;
  const ParameterSet values = document->validate("controller", controller_schema(), errors);
  EXPECT_EQ(errors.size(), 1u);  // Only the required noise.position_m.
  EXPECT_EQ(values.real("horizon_s"), 2.0);
}

// 128 levels of tables load; one more is a parse error at the key, before the parser could
// overflow its stack on deeper dotted keys.
TEST(ConfigLoading, NestingDeeperThan128LevelsIsAParseError) {
  std::string key = "a";
  for (int i = 1; i < 128; ++i) key += ".a";
  EXPECT_NE(ConfigDocument::load(write_temp("depth_128.toml", key + " = 1\n")).document, nullptr);
  const std::string file = write_temp("depth_129.toml", "\n" + key + ".a = 1\n");
  EXPECT_EQ(texts(ConfigDocument::load(file).errors),
            (Strings{file + ":2:1: parse error: keys nested more than 128 levels deep"}));
}

// Text that merely looks deep (dots in strings, comments, numbers, sibling inline tables) is
// not mistaken for nesting.
TEST(ConfigLoading, DotsOutsideKeysDoNotCountAsNesting) {
  std::string dots = "a";
  for (int i = 0; i < 300; ++i) dots += ".a";
  std::string many_tables = "patches = [";
  for (int i = 0; i < 300; ++i) many_tables += "{ a.b = 1.5 }, ";
  many_tables += "]\n";
  std::string reals = "x = [";
  for (int i = 0; i < 300; ++i) reals += "1.5, ";
  reals += "]\n";
  const std::string text = "note = '''\n[" + dots + "]\n" + dots + " = 1\n'''\n" + "\"" + dots +
                           "\" = \"" + dots + "\"\n# " + dots + "\n" + many_tables + reals +
                           "t = 1979-05-27T07:32:00.5Z\n";
  const auto document = load_ok(write_temp("looks_deep.toml", text));
  ASSERT_NE(document, nullptr);
  EXPECT_FALSE(document->contains("a"));  // A quoted key with dots is one key, not a table.
  EXPECT_TRUE(document->contains("patches"));
  EXPECT_TRUE(document->contains("t"));
}

// Builds random valid documents (headers, arrays of tables, dotted keys, inline tables, nested
// arrays) whose depth is known by construction, with the loader's rule: each key part is one
// level, each array or table inside an array is one more, scalars in arrays add none.
class NestedDocumentGenerator {
 public:
  explicit NestedDocumentGenerator(unsigned seed) : random_(seed) {}

  std::string document() {
    max_depth_ = 0;
    std::string text;
    const int tables = pick(1, 3);
    for (int t = 0; t < tables; ++t) {
      const int header_parts = pick(1, 90);
      const bool array_of_tables = pick(0, 2) == 0;
      text += (array_of_tables ? "[[" : "[") + dotted("h" + std::to_string(t), header_parts) +
              (array_of_tables ? "]]\n" : "]\n");
      // An array of tables sits at the header's depth; its element is one deeper.
      const int table_depth = header_parts + (array_of_tables ? 1 : 0);
      note(table_depth);
      const int keys = pick(1, 3);
      for (int k = 0; k < keys; ++k) {
        const int key_parts = pick(1, 60);
        text += dotted("v" + std::to_string(k), key_parts) + " = " +
                value(table_depth + key_parts, pick(0, 60)) + "\n";
      }
    }
    return text;
  }
  int max_depth() const { return max_depth_; }

 private:
  int pick(int low, int high) { return std::uniform_int_distribution<int>(low, high)(random_); }
  void note(int depth) { max_depth_ = std::max(max_depth_, depth); }
  static std::string dotted(const std::string& first, int parts) {
    std::string key = first;
    for (int i = 1; i < parts; ++i) key += i % 2 ? ".a" : ".b";
    return key;
  }

  // A value whose own node is at `depth` (for an array element: `depth` if it is a
  // container; a scalar element adds no level); `budget` bounds how much deeper it may go.
  std::string value(int depth, int budget, bool array_element = false) {
    const int kind = budget <= 0 ? 0 : pick(0, 2);
    if (kind == 0) {
      if (!array_element) note(depth);
      return pick(0, 1) ? "1.5" : "\"x.y.z\"";
    }
    note(depth);
    const int count = pick(1, 3);
    const int deep = pick(0, count - 1);
    std::string text = kind == 1 ? "[" : "{ ";
    for (int i = 0; i < count; ++i) {
      if (i) text += ", ";
      if (kind == 1) {
        text += i == deep ? value(depth + 1, budget - 1, true) : "2";
      } else {
        const int parts = pick(1, 4);
        text += dotted("m" + std::to_string(i), parts) + " = " +
                value(depth + parts, i == deep ? budget - parts : 0);
      }
    }
    return text + (kind == 1 ? "]" : " }");
  }

  std::mt19937 random_;
  int max_depth_ = 0;
};

TEST(ConfigLoading, DocumentsLoadExactlyWhenNestedAtMost128LevelsDeep) {
  NestedDocumentGenerator generator(7u);
  int too_deep = 0;
  constexpr int kDocuments = 200;
  for (int i = 0; i < kDocuments; ++i) {
    const std::string text = generator.document();
    const ConfigLoadResult result = ConfigDocument::load(write_temp("nested.toml", text));
    const bool within_limit = generator.max_depth() <= 128;
    too_deep += within_limit ? 0 : 1;
    ASSERT_EQ(result.document != nullptr, within_limit)
        << "depth " << generator.max_depth() << "\n"
        << text << (result.errors.empty() ? "" : result.errors[0].to_string());
    if (!within_limit) {
      ASSERT_EQ(result.errors.size(), 1u);
      EXPECT_EQ(result.errors[0].message, "parse error: keys nested more than 128 levels deep");
    }
  }
  // Both sides of the limit must be exercised for the test to mean anything.
  EXPECT_GT(too_deep, kDocuments / 10);
  EXPECT_LT(too_deep, kDocuments * 9 / 10);
}

// Each of these once crashed or could crash a naive loader: stack depth, encoding, overflow.
TEST(ConfigLoading, HostileInputIsAnErrorNotACrash) {
  std::string deep_key = "a";
  for (int i = 0; i < 200000; ++i) deep_key += ".a";
  std::string deep_header = "[a";
  for (int i = 0; i < 200000; ++i) deep_header += ".a";
  std::string deep_inline = "x = ";
  for (int i = 0; i < 100; ++i) deep_inline += "{ a.b = ";
  deep_inline += "1";
  for (int i = 0; i < 100; ++i) deep_inline += " }";
  const std::vector<std::pair<std::string, std::string>> inputs = {
      {"deep_key", deep_key + " = 1\n"},
      {"deep_header", deep_header + "]\n"},
      {"deep_array", "x = " + std::string(100000, '[') + std::string(100000, ']') + "\n"},
      {"deep_inline", deep_inline + "\n"},
      {"bad_utf8", "name = \"\xff\xfe\"\n"},
      {"bad_utf8_key", "\xc3\x28 = 1\n"},
      {"huge_integer", "n = 99999999999999999999999\n"},
      {"huge_real", "x = 1e999999\n"},
      {"nul_bytes", std::string("a = 1\0\0\0b = 2\n", 15)},
      {"unterminated", "a = \"\"\"never closed\n"},
      {"redefined", "[a]\nx = 1\n[a]\nx = 2\n"},
  };
  for (const auto& [name, text] : inputs) {
    const ConfigLoadResult result = ConfigDocument::load(write_temp(name + ".toml", text));
    EXPECT_EQ(result.document, nullptr) << name;
    ASSERT_EQ(result.errors.size(), 1u) << name;
    EXPECT_EQ(result.errors[0].message.rfind("parse error: ", 0), 0u)
        << name << ": " << result.errors[0].message;
  }
}

// Random byte edits of a valid file: every outcome is either a document or at least one error,
// and validating whatever loads never throws.
TEST(ConfigLoading, RandomlyCorruptedFilesNeverCrashTheLoaderOrTheValidator) {
  std::ifstream stream(fixture("every_class.toml"), std::ios::binary);
  const std::string original((std::istreambuf_iterator<char>(stream)), {});
  std::mt19937 random(20261213u);
  const std::string alphabet = "[]{}=.,\"'#\n\\ 0123456789abcdefxyz-+e_:\xff\x80";
  int loaded = 0;
  for (int trial = 0; trial < 600; ++trial) {
    std::string text = original;
    const int edits = 1 + static_cast<int>(random() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = random() % text.size();
      const char c = alphabet[random() % alphabet.size()];
      switch (random() % 3) {
        case 0:
          text[at] = c;
          break;
        case 1:
          text.insert(text.begin() + static_cast<std::ptrdiff_t>(at), c);
          break;
        default:
          text.erase(at, 1);
          break;
      }
    }
    const ConfigLoadResult result = ConfigDocument::load(write_temp("fuzz.toml", text));
    ASSERT_NE(result.document == nullptr, result.errors.empty()) << text;
    if (!result.document) continue;
    ++loaded;
    std::vector<ConfigError> errors;
    EXPECT_NO_THROW(result.document->validate("controller", controller_schema(), errors));
    // The merged text loads back to a document that renders identically (after the comment
    // lines, which name the files).
    const std::string text_once = result.document->to_toml();
    const ConfigLoadResult again = ConfigDocument::load(write_temp("fuzz_again.toml", text_once));
    ASSERT_TRUE(again.errors.empty()) << text_once << "\n" << again.errors[0].to_string();
    const std::string text_twice = again.document->to_toml();
    EXPECT_EQ(text_once.substr(text_once.find("\n\n")), text_twice.substr(text_twice.find("\n\n")));
  }
  // Many edits land in values and comments: a good share must still parse, or the test would
  // only exercise the parser's error path.
  EXPECT_GT(loaded, 40);
}

}  // namespace
}  // namespace furrow::runtime
