// PluginLoader: resolves a type name to libfurrow_<type>.so along the search paths, checks
// that the library declares that type (and the slot's kind), and lists what is installed.

#include "furrow/runtime/plugin_loader.hpp"

#include <algorithm>
#include <set>
#include <string>
#include <system_error>
#include <utility>

#include "plugin_loader_text.hpp"

namespace furrow::runtime {
namespace {

constexpr std::string_view kFilePrefix = "libfurrow_";
constexpr std::string_view kFileSuffix = ".so";

bool ends_with(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

std::string library_file_name(std::string_view type) {
  return std::string(kFilePrefix) + std::string(type) + std::string(kFileSuffix);
}

/// "ekf" for "libfurrow_ekf.so"; empty when the name does not have that form.
std::string type_from_file_name(const std::string& file_name) {
  if (file_name.size() <= kFilePrefix.size() + kFileSuffix.size() ||
      file_name.compare(0, kFilePrefix.size(), kFilePrefix) != 0 ||
      !ends_with(file_name, kFileSuffix)) {
    return {};
  }
  return file_name.substr(kFilePrefix.size(),
                          file_name.size() - kFilePrefix.size() - kFileSuffix.size());
}

std::optional<LoadError> check_type(const PluginLibrary& library, std::string_view type) {
  const std::string declared = library.descriptor().type_name;
  if (declared == type) return std::nullopt;
  return LoadError{LoadErrorKind::type_mismatch,
                   library.path().string() + " declares plugin type " + detail::quoted(declared) +
                       ", but was looked up as " + detail::quoted(type) +
                       "; a library for type T must be named " + library_file_name("T") +
                       " and declare T"};
}

std::string describe_locations(const std::vector<SearchPath>& locations) {
  if (locations.empty()) return "no search path at all";
  std::string text;
  for (const SearchPath& location : locations) {
    if (!text.empty()) text += ", ";
    text += location.directory.string();
    if (!location.origin.empty()) text += " (" + location.origin + ")";
  }
  return text;
}

bool is_existing_directory(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_directory(path, ec);
}

bool path_exists(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

/// Library files of the form libfurrow_*.so in `directory`, sorted by file name.
std::vector<std::filesystem::path> plugin_files_in(const std::filesystem::path& directory) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  std::filesystem::directory_iterator it(directory, ec);
  for (; !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    const std::filesystem::path& path = it->path();
    if (type_from_file_name(path.filename().string()).empty()) continue;
    std::error_code type_ec;
    if (it->is_directory(type_ec)) continue;
    files.push_back(path);
  }
  std::sort(files.begin(), files.end(),
            [](const auto& a, const auto& b) { return a.filename() < b.filename(); });
  return files;
}

}  // namespace

PluginLoader::PluginLoader(std::vector<std::filesystem::path> search_paths)
    : paths_(std::move(search_paths)) {
  locations_.reserve(paths_.size());
  for (const auto& path : paths_) locations_.push_back(SearchPath{path, {}});
}

PluginLoader PluginLoader::from_locations(std::vector<SearchPath> locations) {
  std::vector<std::filesystem::path> paths;
  paths.reserve(locations.size());
  for (const auto& location : locations) paths.push_back(location.directory);
  PluginLoader loader(std::move(paths));
  loader.locations_ = std::move(locations);
  return loader;
}

PluginLoader PluginLoader::standard(const std::vector<std::filesystem::path>& config_paths) {
  return from_locations(standard_search_locations(config_paths));
}

bool PluginLoader::names_a_path(std::string_view type_or_path) noexcept {
  return type_or_path.find('/') != std::string_view::npos || ends_with(type_or_path, kFileSuffix);
}

LoadResult<std::shared_ptr<const PluginLibrary>> PluginLoader::open(
    std::string_view type_or_path, const std::filesystem::path& relative_to) const {
  if (type_or_path.empty()) {
    return LoadError{LoadErrorKind::not_found,
                     "no plugin given: expected a type name such as \"ekf\" or a path to a "
                     "plugin library"};
  }
  if (names_a_path(type_or_path)) {
    const std::filesystem::path written{std::string(type_or_path)};
    if (written.is_absolute() || relative_to.empty()) return PluginLibrary::open(written);
    return PluginLibrary::open((relative_to / written).lexically_normal());
  }

  const std::string file_name = library_file_name(type_or_path);
  for (const SearchPath& location : locations_) {
    const std::filesystem::path candidate = location.directory / file_name;
    if (!path_exists(candidate)) continue;
    // The first file found is the one used: a broken library that shadows a good one later
    // in the path is reported rather than silently skipped.
    auto library = PluginLibrary::open(candidate);
    if (!library) return library;
    if (auto mismatch = check_type(*library.value(), type_or_path)) return std::move(*mismatch);
    return library;
  }
  return LoadError{LoadErrorKind::not_found, "plugin " + detail::quoted(type_or_path) +
                                                 " not found: looked for " + file_name + " in " +
                                                 describe_locations(locations_)};
}

LoadResult<std::shared_ptr<const PluginLibrary>> PluginLoader::open(
    std::string_view type_or_path, PluginKind slot_kind,
    const std::filesystem::path& relative_to) const {
  auto library = open(type_or_path, relative_to);
  if (!library) return library;
  const PluginDescriptor& descriptor = library.value()->descriptor();
  if (descriptor.kind != slot_kind) {
    return LoadError{LoadErrorKind::wrong_kind,
                     "plugin " + detail::quoted(descriptor.type_name) + " is " +
                         detail::kind_with_article(descriptor.kind) + ", but the [" +
                         std::string(plugin_kind_name(slot_kind)) + "] slot needs " +
                         detail::kind_with_article(slot_kind)};
  }
  return library;
}

std::vector<PluginInfo> PluginLoader::discover() const {
  std::vector<LoadError> ignored;
  return discover(ignored);
}

std::vector<PluginInfo> PluginLoader::discover(std::vector<LoadError>& rejected) const {
  std::vector<PluginInfo> found;
  std::set<std::string, std::less<>> seen_types;
  for (const SearchPath& location : locations_) {
    if (!is_existing_directory(location.directory)) continue;
    for (const std::filesystem::path& file : plugin_files_in(location.directory)) {
      const std::string file_type = type_from_file_name(file.filename().string());
      if (seen_types.count(file_type) != 0) continue;
      auto library = PluginLibrary::open(file);
      if (!library) {
        rejected.push_back(library.error());
        continue;
      }
      if (auto mismatch = check_type(*library.value(), file_type)) {
        rejected.push_back(std::move(*mismatch));
        continue;
      }
      seen_types.insert(file_type);
      found.push_back(library.value()->info());
    }
  }
  return found;
}

}  // namespace furrow::runtime
