# Furrow: plugin-based estimation and MPC for articulated unmanned ground vehicles.
cmake_minimum_required(VERSION 3.22)
project(furrow VERSION 0.1.0 LANGUAGES CXX)

option(FURROW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FURROW_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
option(FURROW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FURROW_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; preset fuzz)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

# Build tree mirrors the install tree so the binary finds its plugins the same way in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(FURROW_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/furrow/plugins")
set(FURROW_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/${FURROW_PLUGIN_INSTALL_DIR}")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(PkgConfig REQUIRED)
find_package(tomlplusplus 3.3 REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Threads REQUIRED)
include(FurrowSuiteSparse)

if(FURROW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FURROW_FUZZ)
  # Coverage instrumentation everywhere, so the fuzzers see into the libraries they call;
  # only the fuzz binaries link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
# Eigen's alignments and allocator under these flags (the sanitizers' too: Eigen takes its own
# aligned allocator under AddressSanitizer), for the SDK package.
include(FurrowEigenLayout)

include(FurrowPlugin)

add_subdirectory(core/model)
add_subdirectory(core/text)
add_subdirectory(core/reference)
add_subdirectory(core/runtime)
add_subdirectory(core/ocp)
add_subdirectory(plugins)
add_subdirectory(hal)
add_subdirectory(examples/pure_pursuit)
add_subdirectory(examples/qp_solve)

if(FURROW_BUILD_TESTS OR FURROW_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(FurrowInstall)
