# tests/unit/loader: the plugin loader against fixture libraries (valid, broken and foreign).
if(NOT FURROW_BUILD_TESTS)
  return()
endif()

set(LOADER_FIXTURE_DIR "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
set(LOADER_FIXTURE_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
set(loader_fixtures "")

macro(loader_fixture name)
  furrow_add_plugin(${name} ${ARGN} OUTPUT_DIRECTORY "${LOADER_FIXTURE_DIR}" NO_INSTALL)
  list(APPEND loader_fixtures furrow_plugin_${name})
endmacro()

loader_fixture(fixture_estimator SOURCES fixtures/fixture_estimator.cpp)
loader_fixture(fixture_controller SOURCES fixtures/fixture_controller.cpp)
loader_fixture(fixture_throwing SOURCES fixtures/fixture_throwing.cpp)

loader_fixture(fixture_foreign_abi SOURCES fixtures/fixture_estimator.cpp)
target_compile_definitions(furrow_plugin_fixture_foreign_abi PRIVATE
  FURROW_ABI_FINGERPRINT=FURROW_FIXTURE_FOREIGN_FINGERPRINT
  FIXTURE_ESTIMATOR_TYPE="fixture_foreign_abi")

set(handmade_variants
  wrong_size wrong_version null_create misnamed null_descriptor no_destroy throwing_schema)
set(variant_number 0)
foreach(variant IN LISTS handmade_variants)
  math(EXPR variant_number "${variant_number} + 1")
  loader_fixture(fixture_${variant} SOURCES fixtures/handmade_descriptor.cpp)
  target_compile_definitions(furrow_plugin_fixture_${variant} PRIVATE
    FIXTURE_VARIANT=${variant_number} FIXTURE_TYPE_NAME="fixture_${variant}")
endforeach()

# A library that is not a plugin: no descriptor.
add_library(loader_fixture_not_a_plugin MODULE fixtures/not_a_plugin.cpp)
set_target_properties(loader_fixture_not_a_plugin PROPERTIES
  PREFIX lib OUTPUT_NAME furrow_not_a_plugin LIBRARY_OUTPUT_DIRECTORY "${LOADER_FIXTURE_DIR}")
list(APPEND loader_fixtures loader_fixture_not_a_plugin)

# A file that is not a library at all, named like a plugin.
add_custom_command(
  OUTPUT "${LOADER_FIXTURE_DIR}/libfurrow_garbage.so"
  COMMAND "${CMAKE_COMMAND}" -E copy "${LOADER_FIXTURE_SOURCES}/garbage.txt"
          "${LOADER_FIXTURE_DIR}/libfurrow_garbage.so"
  DEPENDS "${LOADER_FIXTURE_SOURCES}/garbage.txt"
  COMMENT "Loader fixture: libfurrow_garbage.so")
add_custom_target(loader_fixture_garbage ALL DEPENDS "${LOADER_FIXTURE_DIR}/libfurrow_garbage.so")
list(APPEND loader_fixtures loader_fixture_garbage)

# A second copy of the estimator in another directory, for search-order tests.
add_custom_command(TARGET furrow_plugin_fixture_estimator POST_BUILD
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${LOADER_FIXTURE_DIR}/shadow"
  COMMAND "${CMAKE_COMMAND}" -E copy "$<TARGET_FILE:furrow_plugin_fixture_estimator>"
          "${LOADER_FIXTURE_DIR}/shadow/libfurrow_fixture_estimator.so")

furrow_add_test(plugin_loader_test
  SOURCES plugin_library_test.cpp plugin_loader_test.cpp plugin_search_paths_test.cpp
          plugin_instance_test.cpp abi_fingerprint_test.cpp
  LIBRARIES Furrow::runtime GTest::gmock ${CMAKE_DL_LIBS}
  TIMEOUT 60)
target_compile_definitions(plugin_loader_test PRIVATE
  FURROW_LOADER_FIXTURE_DIR="${LOADER_FIXTURE_DIR}"
  FURROW_EXPECTED_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${FURROW_PLUGIN_INSTALL_DIR}")
add_dependencies(plugin_loader_test ${loader_fixtures})

# Programs built with one ABI setting other than the SDK's: check_sdk_abi() must refuse each,
# naming the part of the fingerprint that differs. Eigen's alignment as another instruction set
# would make it (16 <-> 32), libstdc++'s pre-C++11 std::string, and Eigen's other allocator.
if(FURROW_EIGEN_MAX_ALIGN_BYTES EQUAL 16)
  set(foreign_alignment 32)
else()
  set(foreign_alignment 16)
endif()
set(abi_probe_alignment_defines
  EIGEN_MAX_ALIGN_BYTES=${foreign_alignment} EIGEN_MAX_STATIC_ALIGN_BYTES=${foreign_alignment}
  "FURROW_EXPECTED_PART=\"heap-align-${foreign_alignment}\"")
set(abi_probe_string_defines
  _GLIBCXX_USE_CXX11_ABI=0 "FURROW_EXPECTED_PART=\"libstdc++-cxx11-abi-0\"")
# Eigen's allocator alone: what -march=native with only the two alignments pinned gets wrong.
if(FURROW_EIGEN_MALLOC_ALREADY_ALIGNED)
  set(abi_probe_allocator_defines EIGEN_MALLOC_ALREADY_ALIGNED=0
    "FURROW_EXPECTED_PART=\"heap-aligned-\"")
else()
  set(abi_probe_allocator_defines EIGEN_MALLOC_ALREADY_ALIGNED=1
    "FURROW_EXPECTED_PART=\"heap-malloc\"")
endif()
foreach(probe alignment string allocator)
  set(target sdk_abi_mismatch_probe_${probe})
  add_executable(${target} sdk_abi_mismatch_probe.cpp)
  target_link_libraries(${target} PRIVATE Furrow::runtime)
  target_compile_definitions(${target} PRIVATE ${abi_probe_${probe}_defines})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/tests")
  add_dependencies(furrow_tests ${target})
  add_test(NAME AbiFingerprint.SdkCheckRefusesAProgramBuiltWithAnother_${probe}
    COMMAND ${target})
  set_tests_properties(AbiFingerprint.SdkCheckRefusesAProgramBuiltWithAnother_${probe}
    PROPERTIES LABELS "unit;loader" TIMEOUT 30)
endforeach()
