// ConfigDocument::load: reads the main file, its scenario chain and the --set overrides into
// one merged tree whose every value remembers where it was defined.
#include <cstdint>
#include <fstream>
#include <iterator>
#include <optional>
#include <system_error>
#include <utility>

#include "config_document_impl.hpp"
#include "config_nesting_scan.hpp"
#include "config_node.hpp"
#include "config_override.hpp"
#include "config_text.hpp"

namespace furrow::runtime {
namespace {

using config_detail::ConfigNode;
namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxFileBytes = 16u << 20;  // Far above any real config; bounds memory.
constexpr std::string_view kScenarioKey = "scenario";

// The location of byte `offset` in `text` (1-based line and column).
SourceLocation location_at(std::string_view text, std::size_t offset, const std::string& file) {
  int line = 1;
  int column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return SourceLocation{file, line, column};
}

// The identity of a file for cycle detection: its canonical path when it can be resolved.
std::string file_identity(const fs::path& file) {
  std::error_code error;
  fs::path canonical = fs::weakly_canonical(file, error);
  if (error) canonical = fs::absolute(file, error).lexically_normal();
  return canonical.string();
}

class ScenarioLoader {
 public:
  explicit ScenarioLoader(std::vector<ConfigError>& errors) : errors_(errors) {}

  /// Loads `file` (shown as `display`) and, first, the scenario it names. `included_from`
  /// is the scenario value that named it (absent for the main file).
  std::optional<ConfigNode> load(const std::string& display,
                                 const std::optional<SourceLocation>& included_from) {
    const std::string identity = file_identity(display);
    for (std::size_t i = 0; i < chain_.size(); ++i) {
      if (chain_[i].identity != identity) continue;
      std::string cycle;
      for (std::size_t k = i; k < chain_.size(); ++k) cycle += chain_[k].display + " -> ";
      errors_.push_back(ConfigError{included_from.value_or(SourceLocation{display, 0, 0}),
                                    std::string(kScenarioKey),
                                    "scenario include cycle: " + cycle + display});
      return std::nullopt;
    }
    std::optional<std::string> text = read(display, included_from);
    if (!text) return std::nullopt;
    std::optional<ConfigNode> tree = parse(*text, display);
    if (!tree) return std::nullopt;
    files_.push_back(display);

    ConfigNode* scenario = tree->find(kScenarioKey);
    if (scenario == nullptr) return tree;
    if (scenario->kind != config_detail::NodeKind::string) {
      errors_.push_back(ConfigError{
          scenario->value_location, std::string(kScenarioKey),
          "expected string, got " + std::string(config_detail::node_kind_name(scenario->kind))});
      return std::nullopt;
    }
    const std::string scenario_display =
        (fs::path(display).parent_path() / scenario->string_value).lexically_normal().string();
    const SourceLocation scenario_site = scenario->value_location;
    tree->erase(kScenarioKey);

    chain_.push_back(ChainEntry{identity, display});
    std::optional<ConfigNode> base = load(scenario_display, scenario_site);
    chain_.pop_back();
    if (!base) return std::nullopt;
    config_detail::merge_into(*base, std::move(*tree));
    base->key_location = SourceLocation{display, 1, 1};
    base->value_location = SourceLocation{display, 1, 1};
    return base;
  }

  std::vector<std::string> take_files() { return std::move(files_); }

 private:
  struct ChainEntry {
    std::string identity;
    std::string display;
  };

  std::optional<std::string> read(const std::string& display,
                                  const std::optional<SourceLocation>& included_from) {
    auto fail = [&](const std::string& reason) {
      if (included_from) {
        errors_.push_back(
            ConfigError{*included_from, std::string(kScenarioKey),
                        "cannot open scenario file " + config_detail::quoted(display) + reason});
      } else {
        errors_.push_back(
            ConfigError{SourceLocation{display, 0, 0}, "", "cannot open config file" + reason});
      }
      return std::optional<std::string>{};
    };
    std::error_code error;
    if (fs::is_directory(display, error)) return fail(" (it is a directory)");
    // Opening a FIFO blocks until a writer comes, and a device may never end: only files.
    const fs::file_status status = fs::status(display, error);
    if (fs::exists(status) && !fs::is_regular_file(status)) {
      return fail(" (not a regular file: a FIFO, socket or device)");
    }
    const std::uintmax_t size = fs::file_size(display, error);
    if (!error && size > kMaxFileBytes) return fail(" (larger than 16 MiB)");
    std::ifstream stream(display, std::ios::binary);
    if (!stream) return fail("");
    // Read in chunks up to the limit: devices and pipes report no size and may never end.
    std::string text;
    char chunk[1 << 16];
    while (stream && text.size() <= kMaxFileBytes) {
      stream.read(chunk, sizeof chunk);
      text.append(chunk, static_cast<std::size_t>(stream.gcount()));
    }
    if (stream.bad()) return fail(" (read error)");
    if (text.size() > kMaxFileBytes) return fail(" (larger than 16 MiB)");
    return text;
  }

  std::optional<ConfigNode> parse(const std::string& text, const std::string& display) {
    auto parse_error = [&](SourceLocation where, std::string description) {
      errors_.push_back(ConfigError{std::move(where), "", "parse error: " + description});
      return std::optional<ConfigNode>{};
    };
    const std::string too_deep =
        "keys nested more than " + std::to_string(config_detail::kMaxNestingDepth) + " levels deep";
    if (const auto violation =
            config_detail::find_excessive_nesting(text, config_detail::kMaxNestingDepth)) {
      return parse_error(location_at(text, violation->offset, display), too_deep);
    }
    try {
      const toml::table table = toml::parse(text, std::string_view(display));
      ConfigNode tree;
      if (!config_detail::convert_table(table, display, tree)) {
        return parse_error(SourceLocation{display, 1, 1}, too_deep);
      }
      return tree;
    } catch (const toml::parse_error& error) {
      const auto& begin = error.source().begin;
      return parse_error(
          SourceLocation{display, static_cast<int>(begin.line), static_cast<int>(begin.column)},
          std::string(error.description()));
    } catch (const std::exception& error) {
      return parse_error(SourceLocation{display, 0, 0}, error.what());
    }
  }

  std::vector<ConfigError>& errors_;
  std::vector<ChainEntry> chain_;
  std::vector<std::string> files_;
};

}  // namespace

ConfigLoadResult ConfigDocument::load(const std::filesystem::path& file,
                                      const std::vector<std::string>& overrides) {
  ConfigLoadResult result;
  try {
    ScenarioLoader loader(result.errors);
    std::optional<ConfigNode> tree = loader.load(file.string(), std::nullopt);
    if (!tree) return result;

    auto impl = std::make_unique<Impl>();
    impl->path = file;
    impl->files = loader.take_files();
    impl->overrides = overrides;
    impl->root = std::move(*tree);
    impl->root.key_location = impl->main_file_start();
    impl->root.value_location = impl->main_file_start();

    for (std::size_t i = 0; i < overrides.size(); ++i) {
      const int index = static_cast<int>(i) + 1;
      config_detail::OverrideParseResult parsed =
          config_detail::parse_override(overrides[i], index);
      if (parsed.error) {
        result.errors.push_back(std::move(*parsed.error));
        continue;
      }
      if (parsed.override_value->key_path.front() == kScenarioKey) {
        result.errors.push_back(ConfigError{parsed.override_value->value.key_location,
                                            std::string(kScenarioKey),
                                            "the scenario include cannot be overridden"});
        continue;
      }
      if (auto error =
              config_detail::apply_override(impl->root, std::move(*parsed.override_value))) {
        result.errors.push_back(std::move(*error));
      }
    }
    if (!result.errors.empty()) return result;
    result.document = std::shared_ptr<const ConfigDocument>(new ConfigDocument(std::move(impl)));
  } catch (const std::exception& error) {
    // Only resource exhaustion gets here; the caller still receives a typed error.
    result.errors.push_back(ConfigError{SourceLocation{file.string(), 0, 0}, "",
                                        std::string("cannot load config: ") + error.what()});
    result.document.reset();
  }
  return result;
}

}  // namespace furrow::runtime
