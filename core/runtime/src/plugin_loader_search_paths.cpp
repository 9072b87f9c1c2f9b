// The standard plugin search order: config, FURROW_PLUGIN_PATH, next to the executable, the
// compiled-in install prefix; absolute, canonical and without duplicates.

#include <boost/dll/runtime_symbol_info.hpp>
#include <cstdlib>
#include <set>
#include <string>
#include <string_view>
#include <system_error>

#include "furrow/runtime/plugin_loader.hpp"

#ifndef FURROW_INSTALL_PLUGIN_DIR
#error "FURROW_INSTALL_PLUGIN_DIR must be defined by the build (core/runtime/CMakeLists.txt)"
#endif

namespace furrow::runtime {
namespace {

/// Absolute and canonical as far as the path exists, so "/a/./b" and "/a/b" compare equal and
/// a directory that does not exist yet is still shown where it would be.
std::filesystem::path normalised(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  if (ec) absolute = path;
  std::filesystem::path canonical = std::filesystem::weakly_canonical(absolute, ec);
  if (ec) return absolute.lexically_normal();
  // weakly_canonical keeps a trailing separator ("/a/b/"); drop it so it matches "/a/b".
  if (!canonical.has_filename() && canonical.has_parent_path() &&
      canonical != canonical.root_path()) {
    canonical = canonical.parent_path();
  }
  return canonical;
}

class LocationList {
 public:
  void add(const std::filesystem::path& directory, std::string_view origin) {
    if (directory.empty()) return;
    std::filesystem::path path = normalised(directory);
    if (!seen_.insert(path.string()).second) return;
    locations_.push_back(SearchPath{std::move(path), std::string(origin)});
  }
  std::vector<SearchPath> take() { return std::move(locations_); }

 private:
  std::set<std::string, std::less<>> seen_;
  std::vector<SearchPath> locations_;
};

}  // namespace

std::vector<SearchPath> PluginLoader::standard_search_locations(
    const std::vector<std::filesystem::path>& config_paths) {
  LocationList list;
  for (const auto& path : config_paths) list.add(path, "config");

  if (const char* variable = std::getenv("FURROW_PLUGIN_PATH")) {
    std::string_view entries = variable;
    while (true) {
      const auto colon = entries.find(':');
      const std::string_view entry = entries.substr(0, colon);
      if (!entry.empty()) list.add(std::filesystem::path(std::string(entry)), "FURROW_PLUGIN_PATH");
      if (colon == std::string_view::npos) break;
      entries.remove_prefix(colon + 1);
    }
  }

  boost::dll::fs::error_code ec;
  const boost::dll::fs::path program = boost::dll::program_location(ec);
  if (!ec) {
    list.add(
        std::filesystem::path(program.parent_path().string()) / ".." / "lib" / "furrow" / "plugins",
        "next to the executable");
  }

  list.add(std::filesystem::path(FURROW_INSTALL_PLUGIN_DIR), "install prefix");
  return list.take();
}

std::vector<std::filesystem::path> PluginLoader::standard_search_paths(
    const std::vector<std::filesystem::path>& config_paths) {
  std::vector<std::filesystem::path> paths;
  for (auto& location : standard_search_locations(config_paths)) {
    paths.push_back(std::move(location.directory));
  }
  return paths;
}

}  // namespace furrow::runtime
