# tests/integration/sdk: install the build tree, build examples/pure_pursuit against it, load
# it; build it and examples/qp_solve for the host CPU (-march=native) against the same SDK.
if(NOT FURROW_BUILD_TESTS)
  return()
endif()

# Needs the whole tree built (cmake --install copies every target), as ctest runs after a build.
add_test(NAME sdk.OutOfTreePluginBuildsAgainstTheInstalledSdkAndIsDescribed
  COMMAND "${CMAKE_COMMAND}"
    "-DFURROW_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "-DEXAMPLE_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/pure_pursuit"
    "-DPROGRAM_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/qp_solve"
    "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/out_of_tree"
    "-DGENERATOR=${CMAKE_GENERATOR}"
    "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DBUILD_TYPE=${CMAKE_BUILD_TYPE}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_plugin_test.cmake")
set_tests_properties(sdk.OutOfTreePluginBuildsAgainstTheInstalledSdkAndIsDescribed PROPERTIES
  LABELS "integration;sdk" TIMEOUT 900 RUN_SERIAL ON)
