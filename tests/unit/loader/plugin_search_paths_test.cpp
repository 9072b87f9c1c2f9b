// PluginLoader::standard_search_paths: config, FURROW_PLUGIN_PATH, next to the executable,
// install prefix; canonical, first occurrence kept, missing directories listed.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "furrow/runtime/plugin_loader.hpp"
#include "loader_test_support.hpp"

namespace furrow::runtime {
namespace {

using ::testing::ElementsAre;
using testing::fixture;
using testing::fixture_dir;
using ::testing::HasSubstr;
using testing::ScopedEnvironment;
using testing::TemporaryDirectory;

namespace fs = std::filesystem;

/// The test binary lives in <build>/tests, so <exe>/../lib/furrow/plugins is the build tree's
/// plugin directory.
fs::path next_to_executable() {
  return fs::weakly_canonical(FURROW_PLUGIN_DIR);
}
fs::path install_prefix() {
  return fs::weakly_canonical(FURROW_EXPECTED_INSTALL_PLUGIN_DIR);
}

TEST(PluginSearchPaths, AreConfigThenEnvironmentThenExecutableThenInstallPrefix) {
  const TemporaryDirectory root;
  for (const char* name : {"config", "env_a", "env_b"}) fs::create_directory(root.path() / name);
  const ScopedEnvironment env("FURROW_PLUGIN_PATH", (root.path() / "env_a").string() + ":" +
                                                        (root.path() / "env_b").string());

  EXPECT_THAT(PluginLoader::standard_search_paths({root.path() / "config"}),
              ElementsAre(root.path() / "config", root.path() / "env_a", root.path() / "env_b",
                          next_to_executable(), install_prefix()));

  const auto locations = PluginLoader::standard_search_locations({root.path() / "config"});
  std::vector<std::string> origins;
  for (const SearchPath& location : locations) origins.push_back(location.origin);
  EXPECT_THAT(origins, ElementsAre("config", "FURROW_PLUGIN_PATH", "FURROW_PLUGIN_PATH",
                                   "next to the executable", "install prefix"));
}

TEST(PluginSearchPaths, IgnoreEmptyEnvironmentEntriesAndAnUnsetVariable) {
  const TemporaryDirectory root;
  const ScopedEnvironment env("FURROW_PLUGIN_PATH", "::" + root.path().string() + "::");
  EXPECT_THAT(PluginLoader::standard_search_paths({}),
              ElementsAre(root.path(), next_to_executable(), install_prefix()));

  const ScopedEnvironment unset("FURROW_PLUGIN_PATH", std::nullopt);
  EXPECT_THAT(PluginLoader::standard_search_paths({}),
              ElementsAre(next_to_executable(), install_prefix()));
}

TEST(PluginSearchPaths, DropDuplicatesByCanonicalPathKeepingTheFirstPosition) {
  const TemporaryDirectory root;
  for (const char* name : {"a", "b", "c"}) fs::create_directory(root.path() / name);
  fs::create_directory_symlink(root.path() / "a", root.path() / "link_to_a");
  const fs::path a = root.path() / "a", b = root.path() / "b", c = root.path() / "c";
  const ScopedEnvironment env("FURROW_PLUGIN_PATH", b.string() + ":" +
                                                        (root.path() / "link_to_a").string() + ":" +
                                                        c.string() + ":" + a.string() + "/");

  EXPECT_THAT(PluginLoader::standard_search_paths({a, root.path() / "b" / ".." / "a", b}),
              ElementsAre(a, b, c, next_to_executable(), install_prefix()));
  // The duplicate keeps the origin of its first occurrence.
  EXPECT_EQ(PluginLoader::standard_search_locations({a, b})[1].origin, "config");
}

TEST(PluginSearchPaths, KeepMissingDirectoriesAndResolveRelativeOnesAgainstTheWorkingDirectory) {
  const TemporaryDirectory root;
  const testing::ScopedWorkingDirectory cwd(root.path());
  const ScopedEnvironment env("FURROW_PLUGIN_PATH", "not/made/yet");
  EXPECT_THAT(PluginLoader::standard_search_paths({"relative_config"}),
              ElementsAre(root.path() / "relative_config", root.path() / "not" / "made" / "yet",
                          next_to_executable(), install_prefix()));
}

TEST(PluginSearchPaths, FurrowPluginPathFindsAPluginAndIsNamedWhenNothingIsFound) {
  const TemporaryDirectory empty_config;
  const ScopedEnvironment env("FURROW_PLUGIN_PATH", fixture_dir().string());
  const PluginLoader loader = PluginLoader::standard({empty_config.path()});

  const auto library = loader.open("fixture_estimator", PluginKind::estimator);
  ASSERT_TRUE(library.ok()) << library.error().message;
  EXPECT_EQ(library.value()->path(), fixture("fixture_estimator"));

  const auto missing = loader.open("fixture_absent");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message,
            "plugin \"fixture_absent\" not found: looked for libfurrow_fixture_absent.so in " +
                empty_config.path().string() + " (config), " + fixture_dir().string() +
                " (FURROW_PLUGIN_PATH), " + next_to_executable().string() +
                " (next to the executable), " + install_prefix().string() + " (install prefix)");
}

}  // namespace
}  // namespace furrow::runtime
