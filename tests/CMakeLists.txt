# tests: unit/ and integration/ (GoogleTest through ctest), bench/ (Google Benchmark).
if(FURROW_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# FURROW_TEST_FOLDERS: when not empty, only these folders of tests/ are built and run
# ("unit/sim;integration/faults;fuzz"); the sanitize preset sets it to its labelled subset.
# The target furrow_tests builds every test that is configured, and what those tests run.
set(FURROW_TEST_FOLDERS "" CACHE STRING "Test folders to configure (empty: all of them)")
add_custom_target(furrow_tests)

function(furrow_test_folder_wanted folder out)
  if(NOT FURROW_TEST_FOLDERS OR "${folder}" IN_LIST FURROW_TEST_FOLDERS)
    set(${out} TRUE PARENT_SCOPE)
  else()
    set(${out} FALSE PARENT_SCOPE)
  endif()
endfunction()

# furrow_add_test(<name> SOURCES <src>... [LIBRARIES <lib>...] [LABELS <label>...])
# One executable per contract; each GoogleTest case becomes its own ctest test.
function(furrow_add_test name)
  cmake_parse_arguments(TEST "" "TIMEOUT" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  if(NOT FURROW_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${TEST_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${TEST_LIBRARIES})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests/support")
  target_compile_definitions(${name} PRIVATE
    FURROW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FURROW_BINARY_DIR="${PROJECT_BINARY_DIR}"
    FURROW_PLUGIN_DIR="${FURROW_PLUGIN_OUTPUT_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/tests")
  add_dependencies(furrow_tests ${name})
  if(NOT TEST_TIMEOUT)
    set(TEST_TIMEOUT 300)
  endif()
  set(properties TIMEOUT ${TEST_TIMEOUT})
  if(TEST_LABELS)
    list(APPEND properties LABELS "${TEST_LABELS}")
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
    PROPERTIES ${properties}
    DISCOVERY_TIMEOUT 60)
endfunction()

# furrow_add_benchmark(<name> SOURCES <src>... [LIBRARIES <lib>...])
function(furrow_add_benchmark name)
  cmake_parse_arguments(BENCH "" "" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT FURROW_BUILD_BENCHMARKS)
    return()
  endif()
  find_package(benchmark REQUIRED)
  add_executable(${name} ${BENCH_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${BENCH_LIBRARIES})
  target_compile_definitions(${name} PRIVATE
    FURROW_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FURROW_PLUGIN_DIR="${FURROW_PLUGIN_OUTPUT_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bench")
endfunction()

if(FURROW_BUILD_TESTS)
  add_subdirectory(support/plugins)
endif()

foreach(area unit integration bench)
  file(GLOB FURROW_TEST_DIRS LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/${area}/*")
  foreach(dir IN LISTS FURROW_TEST_DIRS)
    get_filename_component(folder "${dir}" NAME)
    furrow_test_folder_wanted("${area}/${folder}" wanted)
    if(wanted AND IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
      add_subdirectory("${dir}")
    endif()
  endforeach()
endforeach()

furrow_test_folder_wanted(fuzz wanted)
if(wanted)
  add_subdirectory(fuzz)
endif()
