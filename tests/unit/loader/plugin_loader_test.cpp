// PluginLoader: resolves type names along the search paths in order, tells where it looked,
// checks type and slot kind, accepts explicit paths, and discovers what is installed.

#include "furrow/runtime/plugin_loader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "loader_test_support.hpp"

namespace furrow::runtime {
namespace {

using ::testing::ElementsAre;
using testing::fixture;
using testing::fixture_dir;
using ::testing::HasSubstr;
using testing::shadow_dir;
using ::testing::StartsWith;

TEST(PluginLoader, OpensATypeFromItsLibraryNameInTheSearchPath) {
  const PluginLoader loader({fixture_dir()});
  const auto library = loader.open("fixture_controller");
  ASSERT_TRUE(library.ok()) << library.error().message;
  EXPECT_EQ(library.value()->path(), fixture("fixture_controller"));
  EXPECT_EQ(library.value()->info().kind, PluginKind::controller);
}

TEST(PluginLoader, NotFoundListsEveryDirectorySearchedWithItsOrigin) {
  const auto loader = PluginLoader::from_locations({{"/nonexistent/furrow/a", "config"},
                                                    {fixture_dir(), "FURROW_PLUGIN_PATH"},
                                                    {"/nonexistent/furrow/b", ""}});
  const auto library = loader.open("nmhe");
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::not_found);
  EXPECT_EQ(library.error().message,
            "plugin \"nmhe\" not found: looked for libfurrow_nmhe.so in /nonexistent/furrow/a "
            "(config), " +
                fixture_dir().string() + " (FURROW_PLUGIN_PATH), /nonexistent/furrow/b");
}

TEST(PluginLoader, NotFoundWithNoSearchPathSaysSo) {
  const PluginLoader loader(std::vector<std::filesystem::path>{});
  const auto library = loader.open("ekf");
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::not_found);
  EXPECT_EQ(library.error().message,
            "plugin \"ekf\" not found: looked for libfurrow_ekf.so in no search path at all");
}

TEST(PluginLoader, FirstSearchPathThatHasTheLibraryWins) {
  const auto shadow_first = PluginLoader({shadow_dir(), fixture_dir()}).open("fixture_estimator");
  ASSERT_TRUE(shadow_first.ok()) << shadow_first.error().message;
  EXPECT_EQ(shadow_first.value()->path(), shadow_dir() / "libfurrow_fixture_estimator.so");

  const auto fixtures_first = PluginLoader({fixture_dir(), shadow_dir()}).open("fixture_estimator");
  ASSERT_TRUE(fixtures_first.ok()) << fixtures_first.error().message;
  EXPECT_EQ(fixtures_first.value()->path(), fixture("fixture_estimator"));

  // A directory without the file does not stop the search.
  const auto skipping = PluginLoader({shadow_dir(), fixture_dir()}).open("fixture_controller");
  ASSERT_TRUE(skipping.ok()) << skipping.error().message;
  EXPECT_EQ(skipping.value()->path(), fixture("fixture_controller"));
}

TEST(PluginLoader, ReportsABrokenLibraryRatherThanSkippingToALaterPath) {
  // A broken libfurrow_fixture_estimator.so ahead of the good one: the user must hear about
  // it instead of silently getting another copy.
  const testing::TemporaryDirectory broken;
  std::filesystem::copy_file(fixture("garbage"), broken.path() / "libfurrow_fixture_estimator.so");
  const auto library = PluginLoader({broken.path(), fixture_dir()}).open("fixture_estimator");
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::open_failed);
  EXPECT_THAT(library.error().message,
              StartsWith((broken.path() / "libfurrow_fixture_estimator.so").string() + ": "));
}

TEST(PluginLoader, RefusesALibraryThatDeclaresAnotherType) {
  const auto library = PluginLoader({fixture_dir()}).open("fixture_misnamed");
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::type_mismatch);
  EXPECT_EQ(library.error().message,
            fixture("fixture_misnamed").string() +
                " declares plugin type \"fixture_someone_else\", but was looked up as "
                "\"fixture_misnamed\"; a library for type T must be named libfurrow_T.so and "
                "declare T");
}

TEST(PluginLoader, RefusesAPluginOfAnotherKindForASlot) {
  const PluginLoader loader({fixture_dir()});
  const auto library = loader.open("fixture_estimator", PluginKind::controller);
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::wrong_kind);
  EXPECT_EQ(library.error().message,
            "plugin \"fixture_estimator\" is an estimator, but the [controller] slot needs a "
            "controller");

  const auto hardware = loader.open("fixture_controller", PluginKind::hardware);
  ASSERT_FALSE(hardware.ok());
  EXPECT_EQ(hardware.error().message,
            "plugin \"fixture_controller\" is a controller, but the [hardware] slot needs a "
            "hardware driver");

  const auto matching = loader.open("fixture_estimator", PluginKind::estimator);
  EXPECT_TRUE(matching.ok()) << matching.error().message;
}

TEST(PluginLoader, TakesAValueWithASlashAsAPathRelativeToTheWorkingDirectory) {
  const PluginLoader no_search_paths(std::vector<std::filesystem::path>{});
  const auto absolute = no_search_paths.open(fixture("fixture_controller").string());
  ASSERT_TRUE(absolute.ok()) << absolute.error().message;
  EXPECT_EQ(absolute.value()->path(), fixture("fixture_controller"));

  const testing::ScopedWorkingDirectory cwd(fixture_dir().parent_path());
  const auto relative = no_search_paths.open("fixtures/libfurrow_fixture_controller.so");
  ASSERT_TRUE(relative.ok()) << relative.error().message;
  EXPECT_EQ(relative.value()->path(), fixture("fixture_controller"));
}

TEST(PluginLoader, TakesARelativePathFromTheDirectoryItIsGivenNotTheWorkingDirectory) {
  const PluginLoader no_search_paths(std::vector<std::filesystem::path>{});
  // The working directory holds no controller library; the given directory does.
  const testing::ScopedWorkingDirectory cwd(shadow_dir());
  const auto from_given = no_search_paths.open("libfurrow_fixture_controller.so",
                                               PluginKind::controller, fixture_dir());
  ASSERT_TRUE(from_given.ok()) << from_given.error().message;
  EXPECT_EQ(from_given.value()->path(), fixture("fixture_controller"));

  // Without a directory the working directory is the base (negative control).
  const auto from_cwd =
      no_search_paths.open("libfurrow_fixture_controller.so", PluginKind::controller);
  ASSERT_FALSE(from_cwd.ok());
  EXPECT_EQ(from_cwd.error().message,
            "plugin library " + (shadow_dir() / "libfurrow_fixture_controller.so").string() +
                " not found");
  // An absolute path ignores the directory.
  const auto absolute = no_search_paths.open(fixture("fixture_estimator").string(),
                                             PluginKind::estimator, "/nonexistent");
  EXPECT_TRUE(absolute.ok()) << absolute.error().message;
}

TEST(PluginLoader, TakesAValueEndingInSoAsAPathNotAType) {
  const testing::ScopedWorkingDirectory cwd(fixture_dir());
  // Found in the working directory although no search path contains it.
  const PluginLoader no_search_paths(std::vector<std::filesystem::path>{});
  const auto library = no_search_paths.open("libfurrow_fixture_estimator.so");
  ASSERT_TRUE(library.ok()) << library.error().message;
  EXPECT_EQ(library.value()->path(), fixture("fixture_estimator"));

  // A path is opened as given: the type-name check against the file name does not apply,
  // but the kind check of the slot does.
  const auto misnamed = no_search_paths.open("./libfurrow_fixture_misnamed.so");
  EXPECT_TRUE(misnamed.ok()) << misnamed.error().message;
  const auto wrong_slot =
      no_search_paths.open("libfurrow_fixture_estimator.so", PluginKind::hardware);
  ASSERT_FALSE(wrong_slot.ok());
  EXPECT_EQ(wrong_slot.error().kind, LoadErrorKind::wrong_kind);

  const auto missing = no_search_paths.open("libfurrow_absent.so");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, LoadErrorKind::not_found);
  EXPECT_EQ(missing.error().message,
            "plugin library " + (fixture_dir() / "libfurrow_absent.so").string() + " not found");
}

TEST(PluginLoader, DiscoverListsEveryValidFixtureWithKindAndVersion) {
  std::vector<LoadError> rejected;
  const auto found = PluginLoader({fixture_dir()}).discover(rejected);

  std::vector<std::string> listed;
  for (const PluginInfo& info : found) {
    listed.push_back(info.type_name + " " + std::string(plugin_kind_name(info.kind)) + " " +
                     info.version + " " + info.path.filename().string());
  }
  // Sorted by file name; throwing and null create() pass discovery: only creating fails.
  EXPECT_THAT(listed, ElementsAre("fixture_controller controller 0.4.0 "
                                  "libfurrow_fixture_controller.so",
                                  "fixture_estimator estimator 1.2.3 "
                                  "libfurrow_fixture_estimator.so",
                                  "fixture_null_create estimator 0.0.1 "
                                  "libfurrow_fixture_null_create.so",
                                  "fixture_throwing hardware 1.0.0 "
                                  "libfurrow_fixture_throwing.so"));

  std::map<std::string, LoadErrorKind> rejected_by_file;
  for (const LoadError& error : rejected) {
    const auto colon = error.message.find_first_of(": ");
    rejected_by_file[std::filesystem::path(error.message.substr(0, colon)).filename().string()] =
        error.kind;
  }
  const std::map<std::string, LoadErrorKind> expected_rejections = {
      {"libfurrow_fixture_foreign_abi.so", LoadErrorKind::abi_mismatch},
      {"libfurrow_fixture_misnamed.so", LoadErrorKind::type_mismatch},
      {"libfurrow_fixture_no_destroy.so", LoadErrorKind::bad_descriptor},
      {"libfurrow_fixture_null_descriptor.so", LoadErrorKind::bad_descriptor},
      {"libfurrow_fixture_throwing_schema.so", LoadErrorKind::bad_descriptor},
      {"libfurrow_fixture_wrong_size.so", LoadErrorKind::abi_mismatch},
      {"libfurrow_fixture_wrong_version.so", LoadErrorKind::abi_mismatch},
      {"libfurrow_garbage.so", LoadErrorKind::open_failed},
      {"libfurrow_not_a_plugin.so", LoadErrorKind::not_a_plugin},
  };
  EXPECT_EQ(rejected.size(), expected_rejections.size());
  EXPECT_EQ(rejected_by_file, expected_rejections);
}

TEST(PluginLoader, DiscoverKeepsTheFirstLibraryPerTypeAndSkipsMissingDirectories) {
  std::vector<LoadError> rejected;
  const auto found =
      PluginLoader({"/nonexistent/furrow", shadow_dir(), fixture_dir()}).discover(rejected);
  std::vector<std::filesystem::path> estimator_paths;
  for (const PluginInfo& info : found) {
    if (info.type_name == "fixture_estimator") estimator_paths.push_back(info.path);
  }
  EXPECT_THAT(estimator_paths, ElementsAre(shadow_dir() / "libfurrow_fixture_estimator.so"));
  // The shadow copy comes first: it is in the earlier directory.
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(found.front().path, shadow_dir() / "libfurrow_fixture_estimator.so");
  EXPECT_EQ(found.size(), 4u);
  // The missing directory adds no rejection; the fixture dir's nine broken files do.
  EXPECT_EQ(rejected.size(), 9u);
  for (const LoadError& error : rejected) {
    EXPECT_THAT(error.message, StartsWith(fixture_dir().string())) << error.message;
  }
}

}  // namespace
}  // namespace furrow::runtime
