// The ABI fingerprint: it names the compiler by its own identity and the standard library's
// string ABI, and check_sdk_abi() accepts code built as the SDK was and refuses any other.

#include "furrow/runtime/abi_fingerprint.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "fixtures/foreign_fingerprint.hpp"

namespace furrow::runtime {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string text(long value) {
  return std::to_string(value);
}

std::string compiler_identity() {
#if defined(__clang__)
  return "clang-" + text(__clang_major__) + "." + text(__clang_minor__);
#else
  return "gcc-" + text(__GNUC__) + "." + text(__GNUC_MINOR__);
#endif
}

TEST(AbiFingerprint, ListsVersionCompilerLibraryStandardEigenItsAlignmentsAndAllocator) {
  const std::string expected =
      "furrow-abi-" + text(kAbiVersion) + ";" + compiler_identity() + ";libstdc++-cxx11-abi-" +
      text(_GLIBCXX_USE_CXX11_ABI) + ";cxx-" + text(__cplusplus) + "L;eigen-" +
      text(EIGEN_WORLD_VERSION) + "." + text(EIGEN_MAJOR_VERSION) + "." +
      text(EIGEN_MINOR_VERSION) + ";align-" + text(EIGEN_MAX_STATIC_ALIGN_BYTES) + ";heap-align-" +
      text(EIGEN_MAX_ALIGN_BYTES) +
      (EIGEN_MALLOC_ALREADY_ALIGNED ? std::string(";heap-malloc")
                                    : ";heap-aligned-" + text(EIGEN_DEFAULT_ALIGN_BYTES));
  EXPECT_EQ(std::string(kAbiFingerprint), expected);
}

TEST(AbiFingerprint, NamesClangAsClangNotAsTheGccVersionItImitates) {
  // clang defines __GNUC__ 4 and __GNUC_MINOR__ 2; gcc-4.2 would be a lie from either compiler.
  EXPECT_THAT(std::string(kAbiFingerprint), Not(HasSubstr("gcc-4.2")));
  EXPECT_THAT(std::string(kAbiFingerprint), HasSubstr(";" + compiler_identity() + ";"));
}

TEST(AbiFingerprint, CodeBuiltAsTheSdkWasPassesTheSdkCheck) {
  EXPECT_STREQ(sdk_abi_fingerprint(), kAbiFingerprint);
  const Status status = check_sdk_abi();
  EXPECT_TRUE(status) << status.message();
}

TEST(AbiFingerprint, TheSdkCheckRefusesAnotherFingerprintNamingBoth) {
  const Status status = check_sdk_abi(FURROW_FIXTURE_FOREIGN_FINGERPRINT);
  ASSERT_FALSE(status);
  EXPECT_EQ(status.message(),
            std::string("ABI mismatch: this code was built for \"") +
                FURROW_FIXTURE_FOREIGN_FINGERPRINT + "\" but the Furrow SDK is \"" +
                kAbiFingerprint +
                "\"; build it with the SDK's compiler and the compile definitions of its CMake "
                "package (find_package(furrow) pins Eigen's layout)");
}

}  // namespace
}  // namespace furrow::runtime
