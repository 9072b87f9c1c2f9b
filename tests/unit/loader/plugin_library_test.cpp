// PluginLibrary::open: a valid descriptor is read; every other library is refused with its
// own error kind and a message that names the file and what was expected.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "fixtures/foreign_fingerprint.hpp"
#include "furrow/runtime/plugin_loader.hpp"
#include "loader_test_support.hpp"

namespace furrow::runtime {
namespace {

using testing::fixture;
using testing::fixture_dir;
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(PluginLibrary, OpensAValidPluginAndReadsItsDescriptor) {
  const auto library = PluginLibrary::open(fixture("fixture_estimator"));
  ASSERT_TRUE(library.ok()) << library.error().message;

  const PluginInfo info = library.value()->info();
  EXPECT_EQ(info.type_name, "fixture_estimator");
  EXPECT_EQ(info.kind, PluginKind::estimator);
  EXPECT_EQ(info.version, "1.2.3");
  EXPECT_EQ(info.summary, "Test fixture: scales the measured position");
  EXPECT_EQ(info.path, fixture("fixture_estimator"));

  // The schema read once at open is the one the descriptor declares.
  const ParameterSchema& schema = library.value()->schema();
  ASSERT_EQ(schema.specs().size(), 1u);
  EXPECT_EQ(library.value()->descriptor().schema().specs().size(), 1u);
  const ParameterSpec* gain = schema.find("gain");
  ASSERT_NE(gain, nullptr);
  ASSERT_TRUE(gain->default_value.has_value());
  EXPECT_EQ(std::get<double>(*gain->default_value), 2.0);
}

TEST(PluginLibrary, ReportsAMissingFileAsNotFound) {
  const auto missing = fixture_dir() / "libfurrow_absent.so";
  const auto library = PluginLibrary::open(missing);
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::not_found);
  EXPECT_EQ(library.error().message, "plugin library " + missing.string() + " not found");
}

TEST(PluginLibrary, ReportsAFileTheDynamicLoaderRefusesWithTheLoadersOwnMessage) {
  const auto library = PluginLibrary::open(fixture("garbage"));
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::open_failed);
  EXPECT_THAT(library.error().message,
              StartsWith(fixture("garbage").string() + ": cannot open plugin library: "));
  // glibc's dlerror() text for a file that is long enough but has no ELF magic.
  EXPECT_THAT(library.error().message, HasSubstr("invalid ELF header"));
  // The Boost.DLL wrapper around it is stripped.
  EXPECT_THAT(library.error().message, ::testing::Not(HasSubstr("boost::dll")));
}

TEST(PluginLibrary, RefusesADirectoryAsOpenFailed) {
  const auto library = PluginLibrary::open(fixture_dir());
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::open_failed);
  EXPECT_EQ(library.error().message,
            fixture_dir().string() + ": cannot open plugin library: not a regular file");
}

TEST(PluginLibrary, RefusesALibraryWithoutDescriptorAsNotAPlugin) {
  const auto library = PluginLibrary::open(fixture("not_a_plugin"));
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::not_a_plugin);
  EXPECT_EQ(library.error().message,
            fixture("not_a_plugin").string() +
                ": not a furrow plugin: it exports no furrow_plugin_descriptor (a plugin "
                "declares itself with FURROW_PLUGIN(...))");
}

TEST(PluginLibrary, RefusesAForeignFingerprintNamingBothFingerprints) {
  const auto library = PluginLibrary::open(fixture("fixture_foreign_abi"));
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::abi_mismatch);
  EXPECT_EQ(library.error().message,
            fixture("fixture_foreign_abi").string() + ": ABI mismatch: plugin built for \"" +
                FURROW_FIXTURE_FOREIGN_FINGERPRINT + "\" but this furrow is \"" + kAbiFingerprint +
                "\"; rebuild the plugin against this SDK");
  EXPECT_THAT(library.error().message, HasSubstr("\"furrow-abi-1;gcc-0.0;cxx-0;"));
}

TEST(PluginLibrary, RefusesAnotherDescriptorSizeNamingBothSizes) {
  const auto library = PluginLibrary::open(fixture("fixture_wrong_size"));
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::abi_mismatch);
  const std::string ours = std::to_string(sizeof(PluginDescriptor));
  const std::string theirs = std::to_string(sizeof(PluginDescriptor) + sizeof(void*));
  EXPECT_EQ(library.error().message, fixture("fixture_wrong_size").string() +
                                         ": ABI mismatch: plugin descriptor is " + theirs +
                                         " bytes but this furrow's is " + ours +
                                         " bytes; rebuild the plugin against this SDK");
}

TEST(PluginLibrary, RefusesAnotherAbiVersionNamingBothVersions) {
  const auto library = PluginLibrary::open(fixture("fixture_wrong_version"));
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::abi_mismatch);
  EXPECT_EQ(library.error().message,
            fixture("fixture_wrong_version").string() +
                ": ABI mismatch: plugin built for ABI "
                "version " +
                std::to_string(kAbiVersion + 1) + " but this furrow is ABI version " +
                std::to_string(kAbiVersion) + "; rebuild the plugin against this SDK");
}

TEST(PluginLibrary, RefusesANullDescriptorAsBadDescriptor) {
  const auto library = PluginLibrary::open(fixture("fixture_null_descriptor"));
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::bad_descriptor);
  EXPECT_EQ(library.error().message,
            fixture("fixture_null_descriptor").string() +
                ": invalid plugin descriptor: furrow_plugin_descriptor() returned null");
}

TEST(PluginLibrary, RefusesADescriptorWithoutDestroyAsBadDescriptor) {
  const auto library = PluginLibrary::open(fixture("fixture_no_destroy"));
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::bad_descriptor);
  EXPECT_EQ(library.error().message,
            fixture("fixture_no_destroy").string() +
                ": invalid plugin descriptor: plugin \"fixture_no_destroy\" has no destroy() "
                "function");
}

TEST(PluginLibrary, RefusesALibraryWhoseSchemaThrowsAsBadDescriptorWithTheExceptionsText) {
  const auto library = PluginLibrary::open(fixture("fixture_throwing_schema"));
  ASSERT_FALSE(library.ok());
  EXPECT_EQ(library.error().kind, LoadErrorKind::bad_descriptor);
  EXPECT_EQ(library.error().message,
            fixture("fixture_throwing_schema").string() +
                ": plugin \"fixture_throwing_schema\": schema() threw \"schema table not "
                "built\"");
  // The same hand-written descriptor with a schema() that returns opens (negative control).
  EXPECT_TRUE(PluginLibrary::open(fixture("fixture_null_create")).ok());
}

TEST(PluginLibrary, NamesEveryErrorKindDistinctly) {
  const LoadErrorKind kinds[] = {LoadErrorKind::not_found,     LoadErrorKind::open_failed,
                                 LoadErrorKind::not_a_plugin,  LoadErrorKind::abi_mismatch,
                                 LoadErrorKind::wrong_kind,    LoadErrorKind::create_failed,
                                 LoadErrorKind::type_mismatch, LoadErrorKind::bad_descriptor};
  const char* names[] = {"not_found",  "open_failed",   "not_a_plugin",  "abi_mismatch",
                         "wrong_kind", "create_failed", "type_mismatch", "bad_descriptor"};
  for (std::size_t i = 0; i < std::size(kinds); ++i) {
    EXPECT_EQ(load_error_kind_name(kinds[i]), names[i]);
  }
}

}  // namespace
}  // namespace furrow::runtime
