#include "sweep_spec.hpp"

#include <algorithm>
#include <set>

#include "config_node.hpp"
#include "config_override.hpp"
#include "config_text.hpp"
#include "config_toml_writer.hpp"

namespace furrow::runtime {

namespace {

using config_detail::ConfigNode;
using config_detail::NodeKind;

std::string element_path(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

/// Validates the sweep file's tree, collecting every error.
class SpecReader {
 public:
  SpecReader(const std::filesystem::path& file, std::vector<ConfigError>& errors)
      : file_(file), errors_(errors) {}

  SweepSpec read(const ConfigNode& root) {
    SweepSpec spec;
    spec.file = file_;
    for (const ConfigNode& member : root.children) {
      if (member.key == "strategies") {
        read_strategies(member, spec);
      } else if (member.key == "seeds") {
        read_seeds(member, spec);
      } else if (member.key == "set") {
        spec.set = read_overrides(member, "set");
      } else if (member.key == "scenarios") {
        read_scenarios(member, spec);
      } else if (member.key == "vary") {
        spec.vary = read_axes(member, "vary");
      } else {
        fail(member.key_location, member.key,
             "unknown key; expected one of: strategies, seeds, set, scenarios, vary");
      }
    }
    const SourceLocation start{file_.string(), 1, 1};
    if (root.find("strategies") == nullptr) {
      fail(start, "strategies", "missing required key (array of strings): the strategy configs");
    }
    if (root.find("seeds") == nullptr) {
      fail(start, "seeds", "missing required key (array of integers): the seeds of every cell");
    }
    if (spec.scenarios.empty() && root.find("scenarios") == nullptr) {
      spec.scenarios.push_back({"default", {}, {}});
    }
    return spec;
  }

 private:
  void fail(const SourceLocation& where, const std::string& key, std::string message) {
    errors_.push_back({where, key, std::move(message)});
  }

  /// The elements of a non-empty array of `kind`; an error per element of another kind.
  std::vector<const ConfigNode*> elements(const ConfigNode& node, const std::string& path,
                                          NodeKind kind, const char* what) {
    std::vector<const ConfigNode*> found;
    if (node.kind != NodeKind::array) {
      fail(node.value_location, path,
           std::string("expected array of ") + what + ", got " +
               std::string(config_detail::node_kind_name(node.kind)));
      return found;
    }
    for (std::size_t i = 0; i < node.children.size(); ++i) {
      const ConfigNode& element = node.children[i];
      if (element.kind != kind) {
        fail(element.value_location, element_path(path, i),
             std::string("expected ") + std::string(config_detail::node_kind_name(kind)) +
                 ", got " + std::string(config_detail::node_kind_name(element.kind)));
        continue;
      }
      found.push_back(&element);
    }
    return found;
  }

  void read_strategies(const ConfigNode& node, SweepSpec& spec) {
    const auto found = elements(node, "strategies", NodeKind::string, "strings");
    if (node.kind == NodeKind::array && node.children.empty()) {
      fail(node.value_location, "strategies", "expected at least one strategy config");
    }
    std::set<std::string> names;
    for (std::size_t i = 0; i < found.size(); ++i) {
      const ConfigNode& element = *found[i];
      // Relative to the file that wrote it (a sweep file can start from another one).
      const std::filesystem::path config =
          (std::filesystem::path(element.value_location.file).parent_path() / element.string_value)
              .lexically_normal();
      const std::string name = config.stem().string();
      std::error_code error;
      if (!std::filesystem::is_regular_file(config, error)) {
        fail(element.value_location, "strategies",
             "cannot open strategy config file " + config_detail::quoted(config.string()));
      } else if (!names.insert(name).second) {
        fail(element.value_location, "strategies",
             "two strategies named " + config_detail::quoted(name) + " (the file's stem)");
      }
      spec.strategies.push_back({name, config, element.value_location});
    }
  }

  void read_seeds(const ConfigNode& node, SweepSpec& spec) {
    const auto found = elements(node, "seeds", NodeKind::integer, "integers");
    if (node.kind == NodeKind::array && node.children.empty()) {
      fail(node.value_location, "seeds", "expected at least one seed");
    }
    for (const ConfigNode* element : found) {
      if (element->integer_value < 0) {
        fail(element->value_location, "seeds",
             "value " + std::to_string(element->integer_value) + " is out of range [0, inf]");
        continue;
      }
      const auto seed = static_cast<std::uint64_t>(element->integer_value);
      if (std::find(spec.seeds.begin(), spec.seeds.end(), seed) != spec.seeds.end()) {
        fail(element->value_location, "seeds", "seed " + std::to_string(seed) + " given twice");
        continue;
      }
      spec.seeds.push_back(seed);
    }
  }

  std::vector<SweepOverride> read_overrides(const ConfigNode& node, const std::string& path) {
    std::vector<SweepOverride> overrides;
    for (const ConfigNode* element : elements(node, path, NodeKind::string, "strings")) {
      if (check_override(element->string_value, element->value_location, path)) {
        overrides.push_back({element->string_value, element->value_location});
      }
    }
    return overrides;
  }

  /// Whether `text` reads as a `--set` override; the error points into the sweep file.
  bool check_override(const std::string& text, const SourceLocation& where,
                      const std::string& path) {
    auto parsed = config_detail::parse_override(text, 1);
    if (parsed.error) {
      fail(where, path, parsed.error->message);
      return false;
    }
    if (parsed.override_value->key_path.front() == "scenario") {
      fail(where, path, "the scenario include cannot be overridden");
      return false;
    }
    return true;
  }

  void read_scenarios(const ConfigNode& node, SweepSpec& spec);
  std::vector<SweepAxis> read_axes(const ConfigNode& node, const std::string& path);
  void read_axes_into(const ConfigNode& table, const std::string& key_prefix,
                      const std::string& path, std::vector<SweepAxis>& axes);
  void read_axis(const ConfigNode& values, const std::string& key, const std::string& path,
                 std::vector<SweepAxis>& axes);

  std::filesystem::path file_;
  std::vector<ConfigError>& errors_;
};

void SpecReader::read_scenarios(const ConfigNode& node, SweepSpec& spec) {
  std::set<std::string> names;
  const auto found = elements(node, "scenarios", NodeKind::table, "tables");
  if (node.kind == NodeKind::array && node.children.empty()) {
    fail(node.value_location, "scenarios",
         "expected at least one scenario (or no key: one "
         "\"default\" scenario)");
  }
  for (std::size_t i = 0; i < found.size(); ++i) {
    const std::string path = element_path("scenarios", i);
    SweepScenario scenario;
    for (const ConfigNode& member : found[i]->children) {
      const std::string member_path = path + "." + member.key;
      if (member.key == "name" && member.kind == NodeKind::string) {
        scenario.name = member.string_value;
        if (scenario.name.empty() || !config_detail::is_bare_key(scenario.name)) {
          fail(member.value_location, member_path,
               "expected a name of letters, digits, '_' and '-'");
        } else if (!names.insert(scenario.name).second) {
          fail(member.value_location, member_path,
               "two scenarios named " + config_detail::quoted(scenario.name));
        }
      } else if (member.key == "name") {
        fail(member.value_location, member_path,
             "expected string, got " + std::string(config_detail::node_kind_name(member.kind)));
      } else if (member.key == "set") {
        scenario.set = read_overrides(member, member_path);
      } else if (member.key == "vary") {
        scenario.vary = read_axes(member, member_path);
      } else {
        fail(member.key_location, member_path, "unknown key; expected one of: name, set, vary");
      }
    }
    if (found[i]->find("name") == nullptr) {
      fail(found[i]->value_location, path + ".name", "missing required key (string)");
    }
    spec.scenarios.push_back(std::move(scenario));
  }
}

std::vector<SweepAxis> SpecReader::read_axes(const ConfigNode& node, const std::string& path) {
  std::vector<SweepAxis> axes;
  if (!node.is_table()) {
    fail(node.value_location, path,
         "expected table, got " + std::string(config_detail::node_kind_name(node.kind)));
    return axes;
  }
  read_axes_into(node, "", path, axes);
  return axes;
}

// `a.b = [..]` nests tables and `"a.b" = [..]` does not: both name the override key a.b.
void SpecReader::read_axes_into(const ConfigNode& table, const std::string& key_prefix,
                                const std::string& path, std::vector<SweepAxis>& axes) {
  for (const ConfigNode& member : table.children) {
    const std::string key = key_prefix.empty() ? member.key : key_prefix + "." + member.key;
    const std::string member_path = path + "." + member.key;
    if (member.is_table()) {
      read_axes_into(member, key, member_path, axes);
    } else {
      read_axis(member, key, member_path, axes);
    }
  }
}

void SpecReader::read_axis(const ConfigNode& values, const std::string& key,
                           const std::string& path, std::vector<SweepAxis>& axes) {
  if (values.kind != NodeKind::array || values.children.empty()) {
    fail(values.value_location, path, "expected a non-empty array of the key's values");
    return;
  }
  for (const SweepAxis& axis : axes) {
    if (axis.key == key) return fail(values.key_location, path, "key varied twice");
  }
  SweepAxis axis;
  axis.key = key;
  for (const ConfigNode& value : values.children) {
    const std::string label = config_detail::render_inline_value(value);
    const std::string text = key + "=" + label;
    if (!check_override(text, value.value_location, path)) return;
    axis.labels.push_back(label);
    axis.values.push_back({text, value.value_location});
  }
  axes.push_back(std::move(axis));
}

}  // namespace

SweepSpecResult load_sweep_spec(const std::filesystem::path& file) {
  SweepSpecResult result;
  ConfigLoadResult loaded = ConfigDocument::load(file);
  if (!loaded.document) {
    result.errors = std::move(loaded.errors);
    return result;
  }
  SpecReader reader(file, result.errors);
  SweepSpec spec = reader.read(loaded.document->tree());
  if (result.errors.empty()) result.spec = std::move(spec);
  return result;
}

}  // namespace furrow::runtime
