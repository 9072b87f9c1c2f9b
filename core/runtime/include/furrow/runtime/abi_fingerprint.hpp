#pragma once
// The ABI fingerprint: what must match between two pieces of code for C++ objects (Eigen
// matrices, std::string, std::vector, classes with virtual functions) to cross from one to the
// other. The loader compares a plugin's against the core's; a program that links the SDK's
// libraries directly compares its own against the SDK's with check_sdk_abi().
//
// The installed CMake package pins Eigen's layout for its users to the SDK's (INTERFACE compile
// definitions of furrow::model: EIGEN_MAX_ALIGN_BYTES, EIGEN_MAX_STATIC_ALIGN_BYTES,
// EIGEN_MALLOC_ALREADY_ALIGNED), so a user built for another instruction set (-march=native)
// still gets the SDK's layout and allocator; check_sdk_abi() is for code built without the
// package, or with the definitions removed.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <version>

#include "furrow/runtime/status.hpp"

#define FURROW_ABI_STRINGIFY_IMPL(x) #x
#define FURROW_ABI_STRINGIFY(x) FURROW_ABI_STRINGIFY_IMPL(x)
/// Bumped whenever a public interface header changes incompatibly (2: VehicleConstants gained
/// the hitch layout; 3: ControlRequest gained the measurement; 4: PluginContext gained the
/// stop request; 5: the descriptor gained validate, which replaced the separate table-check
/// symbol; 6: the fingerprint gained the compiler's own identity and the standard library's
/// ABI).
#define FURROW_ABI_VERSION 6

// clang defines __GNUC__ too (as 4.2), so it is asked first.
#if defined(__clang__)
#define FURROW_ABI_COMPILER \
  "clang-" FURROW_ABI_STRINGIFY(__clang_major__) "." FURROW_ABI_STRINGIFY(__clang_minor__)
#elif defined(__GNUC__)
#define FURROW_ABI_COMPILER \
  "gcc-" FURROW_ABI_STRINGIFY(__GNUC__) "." FURROW_ABI_STRINGIFY(__GNUC_MINOR__)
#else
#error "Furrow's ABI fingerprint knows GCC and clang only"
#endif

// The standard library and, for libstdc++, which std::string/std::list layout it uses
// (_GLIBCXX_USE_CXX11_ABI, which -D_GLIBCXX_USE_CXX11_ABI=0 switches per translation unit).
#if defined(_LIBCPP_VERSION)
#define FURROW_ABI_STDLIB "libc++-abi-" FURROW_ABI_STRINGIFY(_LIBCPP_ABI_VERSION)
#elif defined(__GLIBCXX__)
#define FURROW_ABI_STDLIB "libstdc++-cxx11-abi-" FURROW_ABI_STRINGIFY(_GLIBCXX_USE_CXX11_ABI)
#else
#error "Furrow's ABI fingerprint knows libstdc++ and libc++ only"
#endif

#ifndef FURROW_ABI_FINGERPRINT
/// ABI version, compiler and its version, standard library ABI, C++ standard, Eigen version,
/// and what the instruction set (-march, the `native` preset) changes in Eigen: the alignment
/// of fixed-size members (align-, the layout of every struct holding one), the alignment Eigen
/// assumes of its heap blocks (heap-align-), and how it allocates them (heap-malloc: plain
/// malloc/free; heap-aligned-N: its own N-byte aligned blocks, which plain free() cannot
/// release). The allocator follows the widest vector the compiler may use, not
/// EIGEN_MAX_ALIGN_BYTES alone, so memory allocated on one side and freed on the other needs all
/// of them to match.
// clang-format off
#define FURROW_ABI_EIGEN                                                                   \
  "eigen-" FURROW_ABI_STRINGIFY(EIGEN_WORLD_VERSION) "." FURROW_ABI_STRINGIFY(             \
      EIGEN_MAJOR_VERSION) "." FURROW_ABI_STRINGIFY(EIGEN_MINOR_VERSION)
#if EIGEN_MALLOC_ALREADY_ALIGNED
#define FURROW_ABI_HEAP_ALLOCATOR "heap-malloc"
#else
#define FURROW_ABI_HEAP_ALLOCATOR "heap-aligned-" FURROW_ABI_STRINGIFY(EIGEN_DEFAULT_ALIGN_BYTES)
#endif
#define FURROW_ABI_ALIGNMENT                                                               \
  "align-" FURROW_ABI_STRINGIFY(EIGEN_MAX_STATIC_ALIGN_BYTES)                              \
  ";heap-align-" FURROW_ABI_STRINGIFY(EIGEN_MAX_ALIGN_BYTES) ";" FURROW_ABI_HEAP_ALLOCATOR
#define FURROW_ABI_FINGERPRINT                                                             \
  "furrow-abi-" FURROW_ABI_STRINGIFY(FURROW_ABI_VERSION) ";" FURROW_ABI_COMPILER           \
  ";" FURROW_ABI_STDLIB ";cxx-" FURROW_ABI_STRINGIFY(__cplusplus) ";" FURROW_ABI_EIGEN     \
  ";" FURROW_ABI_ALIGNMENT
// clang-format on
#endif

namespace furrow::runtime {

inline constexpr std::uint32_t kAbiVersion = FURROW_ABI_VERSION;

/// The fingerprint of the code that includes this header, as its compiler sees it.
inline constexpr const char* kAbiFingerprint = FURROW_ABI_FINGERPRINT;

/// The fingerprint libfurrow_runtime was compiled with (the SDK's). Plain C data, so that it
/// can be read whatever the caller's ABI.
const char* sdk_abi_fingerprint() noexcept;

/// Status::ok() when `caller_fingerprint` (by default the fingerprint of the code that calls
/// it, as its own compiler sees it) is the SDK's; otherwise an error naming both. Call it
/// before the first SDK object is made: a mismatch in Eigen's alignment otherwise shows as a
/// crash inside Eigen on an object the SDK allocated.
inline Status check_sdk_abi(std::string_view caller_fingerprint = FURROW_ABI_FINGERPRINT) {
  const std::string_view sdk = sdk_abi_fingerprint();
  if (caller_fingerprint == sdk) return Status::ok();
  return Status::error("ABI mismatch: this code was built for \"" +
                       std::string(caller_fingerprint) + "\" but the Furrow SDK is \"" +
                       std::string(sdk) +
                       "\"; build it with the SDK's compiler and the compile definitions of "
                       "its CMake package (find_package(furrow) pins Eigen's layout)");
}

}  // namespace furrow::runtime
