#pragma once
// Strict TOML configuration. A config file may name a scenario file (`scenario = "path"`,
// relative to itself) whose tables it extends and overrides key by key; `--set key=value`
// overrides come last. Every value remembers the file, line and column it came from, so each
// error reads `file:line:col: key.path: message`. The messages are listed in
// docs/configuration.md.

#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "furrow/runtime/parameters.hpp"

namespace furrow::runtime {

struct SourceLocation {
  std::string file;  ///< As given, or as resolved from `scenario`; "<command line>" for --set.
  int line = 0;      ///< 1-based; 0 when unknown. For --set: the override's 1-based index.
  int column = 0;    ///< 1-based; 0 when unknown. For --set: the column in that override.
};

struct ConfigError {
  SourceLocation where;
  std::string key_path;  ///< Dotted from the document root, e.g. "controller.horizon_s".
  std::string message;
  /// "file:line:col: key.path: message"; the key part is omitted when empty, line and column
  /// when 0 ("file: key.path: message").
  std::string to_string() const;
};

class ConfigDocument;
namespace config_detail {
struct ConfigNode;
}

struct ConfigLoadResult {
  std::shared_ptr<const ConfigDocument> document;  ///< Null when errors is non-empty.
  std::vector<ConfigError> errors;                 ///< Parse errors, bad includes, bad --set.
};

class ConfigDocument {
 public:
  /// Parses `file`, its scenario (recursively, cycles are an error) and the overrides, each
  /// "dotted.key=value" with a TOML value; a value that is not valid TOML is taken as a string.
  /// Never throws; nesting deeper than 128 tables/arrays and files over 16 MiB are errors.
  static ConfigLoadResult load(const std::filesystem::path& file,
                               const std::vector<std::string>& overrides = {});
  ~ConfigDocument();

  const std::filesystem::path& path() const noexcept;
  /// The files merged into this document: the main file first, then its scenario chain.
  const std::vector<std::string>& files() const noexcept;

  /// True when the dotted key exists (table or value).
  bool contains(std::string_view dotted_key) const;
  /// True when the dotted key exists and is a table.
  bool is_table(std::string_view dotted_key) const;
  /// The string at `dotted_key`, or nullopt when absent or not a string.
  std::optional<std::string> string_at(std::string_view dotted_key) const;
  /// Where the key `dotted_key` was written (for --set: the override); the main file at 1:1
  /// when absent or empty.
  SourceLocation location_of(std::string_view dotted_key) const;
  /// Directory of the file that defined `dotted_key` (for resolving relative paths).
  std::filesystem::path directory_of(std::string_view dotted_key) const;

  /// Validates the table at `table_key` against `schema`: appends one error per unknown key,
  /// wrong type, value out of range / not among choices, missing required key. Keys listed in
  /// `reserved_keys` (e.g. "type") are allowed and skipped. Returns the values with defaults
  /// filled in (entries with errors hold their defaults, when they have one). Errors come in
  /// document order, each table's missing required keys first (located at the table, or at
  /// the nearest enclosing table that exists when it is absent).
  ParameterSet validate(std::string_view table_key, const ParameterSchema& schema,
                        std::vector<ConfigError>& errors,
                        std::span<const std::string_view> reserved_keys = {}) const;

  /// Appends an error for every top-level key not in `allowed` (the root may also hold
  /// `scenario`).
  void check_top_level(std::span<const std::string_view> allowed,
                       std::vector<ConfigError>& errors) const;

  /// The merged tree, for the runtime's readers of its own file formats (the sweep file).
  const config_detail::ConfigNode& tree() const noexcept;

  /// The whole merged document as TOML text (written next to each run's log for provenance).
  std::string to_toml() const;

 private:
  struct Impl;
  explicit ConfigDocument(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow::runtime
