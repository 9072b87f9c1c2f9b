#pragma once
// Finds and opens plugin libraries (Boost.DLL), checks their descriptor and creates
// instances whose deleter keeps the library loaded for as long as the instance lives.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "furrow/runtime/abi.hpp"

namespace furrow::runtime {

class PluginLibrary;

enum class LoadErrorKind {
  not_found,       ///< No library for this type in any search path (lists where it looked).
  open_failed,     ///< The file exists but the dynamic loader refused it.
  not_a_plugin,    ///< The library exports no furrow_plugin_descriptor.
  abi_mismatch,    ///< Descriptor size, ABI version or fingerprint differs from the core's.
  wrong_kind,      ///< e.g. an estimator named in the [controller] slot.
  create_failed,   ///< The plugin's create() threw or returned null.
  type_mismatch,   ///< libfurrow_<type>.so declares another type name in its descriptor.
  bad_descriptor,  ///< The descriptor passes the ABI checks but is null or has a null/invalid
                   ///< field.
};

/// "not_found", "open_failed", ... (for logs and tests).
std::string_view load_error_kind_name(LoadErrorKind kind) noexcept;

struct LoadError {
  LoadErrorKind kind = LoadErrorKind::not_found;
  std::string message;  ///< Complete, user-facing, names the type/path and what was expected.
};

/// Either a value or a LoadError.
template <class T>
class LoadResult {
 public:
  LoadResult(T value) : value_(std::move(value)) {}
  LoadResult(LoadError error) : error_(std::move(error)) {}
  bool ok() const noexcept { return value_.has_value(); }
  explicit operator bool() const noexcept { return ok(); }
  T& value() { return *value_; }
  const T& value() const { return *value_; }
  const LoadError& error() const { return error_; }

 private:
  std::optional<T> value_;
  LoadError error_;
};

/// Destroys an instance through its own library, then lets the library go, so the library
/// outlives every object created from it.
struct PluginDeleter {
  /// Mutable so that the call itself releases the library (unique_ptr::reset() keeps its
  /// deleter alive, and with it the library, otherwise).
  mutable std::shared_ptr<const PluginLibrary> library;
  void operator()(Plugin* plugin) const noexcept;
};

template <class T>
using PluginHandle = std::unique_ptr<T, PluginDeleter>;

struct PluginInfo {
  std::string type_name;
  PluginKind kind = PluginKind::estimator;
  std::string version;
  std::string summary;
  std::filesystem::path path;
};

class PluginLibrary {
 public:
  /// Opens `path` and validates its descriptor: struct size, ABI version and fingerprint
  /// first, then the other fields, then calls schema() once (guarded: an exception is a
  /// bad_descriptor error). Does not check the type name against the file name.
  static LoadResult<std::shared_ptr<const PluginLibrary>> open(const std::filesystem::path& path);
  ~PluginLibrary();

  const PluginDescriptor& descriptor() const noexcept { return *descriptor_; }
  const std::filesystem::path& path() const noexcept { return path_; }
  /// What the descriptor's schema() returned when the library was opened.
  const ParameterSchema& schema() const noexcept { return schema_; }
  PluginInfo info() const;

 private:
  struct Impl;
  PluginLibrary(std::unique_ptr<Impl> impl, const PluginDescriptor* descriptor,
                ParameterSchema schema, std::filesystem::path path);
  std::unique_ptr<Impl> impl_;
  const PluginDescriptor* descriptor_;
  ParameterSchema schema_;
  std::filesystem::path path_;
};

/// One directory the loader searches, and where it came from (for "not found" messages).
struct SearchPath {
  std::filesystem::path directory;
  /// "config", "FURROW_PLUGIN_PATH", "next to the executable", "install prefix"; or empty.
  std::string origin;
};

class PluginLoader {
 public:
  /// Searches `search_paths` in order.
  explicit PluginLoader(std::vector<std::filesystem::path> search_paths);
  /// Searches `locations` in order; their origins appear in "not found" messages.
  static PluginLoader from_locations(std::vector<SearchPath> locations);
  /// from_locations(standard_search_locations(config_paths)).
  static PluginLoader standard(const std::vector<std::filesystem::path>& config_paths);

  /// The standard search order: `config_paths` (from the config's [plugins] table), then
  /// each entry of FURROW_PLUGIN_PATH (':'-separated), then <exe>/../lib/furrow/plugins
  /// (build tree and install prefix alike), then the compiled-in install prefix.
  /// Empty FURROW_PLUGIN_PATH entries are ignored. Paths are made absolute (relative ones
  /// against the working directory) and canonical; duplicates keep their first position.
  /// Directories that do not exist stay in the list, so messages tell where it looked.
  static std::vector<std::filesystem::path> standard_search_paths(
      const std::vector<std::filesystem::path>& config_paths);
  /// standard_search_paths() with the origin of each directory.
  static std::vector<SearchPath> standard_search_locations(
      const std::vector<std::filesystem::path>& config_paths);

  /// `type_or_path` is a type name ("ekf" -> libfurrow_ekf.so, first search path that has the
  /// file wins, and the descriptor must declare that type) or, when it names a path (see
  /// names_a_path()), a library file: a relative one is taken from `relative_to` (a config
  /// passes the directory of the file that sets `type`), or from the working directory when
  /// `relative_to` is empty.
  LoadResult<std::shared_ptr<const PluginLibrary>> open(
      std::string_view type_or_path, const std::filesystem::path& relative_to = {}) const;
  /// open() and check that the descriptor's kind matches `slot_kind`.
  LoadResult<std::shared_ptr<const PluginLibrary>> open(
      std::string_view type_or_path, PluginKind slot_kind,
      const std::filesystem::path& relative_to = {}) const;

  /// True when `type_or_path` is a path to a library rather than a type name: it contains '/'
  /// or ends in ".so".
  static bool names_a_path(std::string_view type_or_path) noexcept;

  /// Every valid libfurrow_*.so in the search paths (first one wins per type name), in search
  /// order and by file name within a directory. Missing directories are skipped quietly.
  std::vector<PluginInfo> discover() const;
  /// discover(), and appends why each rejected libfurrow_*.so was rejected to `rejected`.
  std::vector<PluginInfo> discover(std::vector<LoadError>& rejected) const;

  const std::vector<std::filesystem::path>& search_paths() const noexcept { return paths_; }
  const std::vector<SearchPath>& locations() const noexcept { return locations_; }

 private:
  std::vector<SearchPath> locations_;
  std::vector<std::filesystem::path> paths_;  ///< locations_' directories.
};

/// Creates an instance; the kind must match T (checked).
template <class T>
LoadResult<PluginHandle<T>> create_instance(const std::shared_ptr<const PluginLibrary>& library);

extern template LoadResult<PluginHandle<Estimator>> create_instance<Estimator>(
    const std::shared_ptr<const PluginLibrary>&);
extern template LoadResult<PluginHandle<Controller>> create_instance<Controller>(
    const std::shared_ptr<const PluginLibrary>&);
extern template LoadResult<PluginHandle<Hardware>> create_instance<Hardware>(
    const std::shared_ptr<const PluginLibrary>&);

}  // namespace furrow::runtime
