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
  not_found,      ///< No library for this type in any search path (lists where it looked).
  open_failed,    ///< The file exists but the dynamic loader refused it.
  not_a_plugin,   ///< The library exports no furrow_plugin_descriptor.
  abi_mismatch,   ///< Descriptor size, ABI version or fingerprint differs from the core's.
  wrong_kind,     ///< e.g. an estimator named in the [controller] slot.
  create_failed,  ///< The plugin's create() threw or returned null.
};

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

/// Destroys an instance through its own library, then lets the library go.
struct PluginDeleter {
  std::shared_ptr<const PluginLibrary> library;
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
  /// Opens `path` and validates its descriptor.
  static LoadResult<std::shared_ptr<const PluginLibrary>> open(const std::filesystem::path& path);
  ~PluginLibrary();

  const PluginDescriptor& descriptor() const noexcept { return *descriptor_; }
  const std::filesystem::path& path() const noexcept { return path_; }
  PluginInfo info() const;

 private:
  struct Impl;
  PluginLibrary(std::unique_ptr<Impl> impl, const PluginDescriptor* descriptor,
                std::filesystem::path path);
  std::unique_ptr<Impl> impl_;
  const PluginDescriptor* descriptor_;
  std::filesystem::path path_;
};

class PluginLoader {
 public:
  /// Searches `search_paths` in order.
  explicit PluginLoader(std::vector<std::filesystem::path> search_paths);

  /// The standard search order: `config_paths` (from the config's [plugins] table), then
  /// each entry of FURROW_PLUGIN_PATH (':'-separated), then <exe>/../lib/furrow/plugins
  /// (build tree and install prefix alike), then the compiled-in install prefix.
  static std::vector<std::filesystem::path> standard_search_paths(
      const std::vector<std::filesystem::path>& config_paths);

  /// `type_or_path` is a type name ("ekf" -> libfurrow_ekf.so) or a path to a library.
  LoadResult<std::shared_ptr<const PluginLibrary>> open(std::string_view type_or_path) const;
  /// open() and check that the descriptor's kind matches `slot_kind`.
  LoadResult<std::shared_ptr<const PluginLibrary>> open(std::string_view type_or_path,
                                                        PluginKind slot_kind) const;

  /// Every valid plugin library in the search paths (first one wins per type name).
  std::vector<PluginInfo> discover() const;

  const std::vector<std::filesystem::path>& search_paths() const noexcept { return paths_; }

 private:
  std::vector<std::filesystem::path> paths_;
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
