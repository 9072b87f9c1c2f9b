# tests/support/plugins: test-only plugins that misbehave on chosen calls (throw, fail, NaN or
# Inf with an ok status, sleep past a deadline), built only with the tests and never installed.
# Tests find them in FURROW_TEST_PLUGIN_DIR ([plugins] search_paths or FURROW_PLUGIN_PATH).
set(FURROW_TEST_PLUGIN_DIR "${PROJECT_BINARY_DIR}/tests/plugins" CACHE INTERNAL
  "Where the test-only plugins are built")
add_library(furrow_injected_fault STATIC injected_fault.cpp)
target_link_libraries(furrow_injected_fault PUBLIC Furrow::runtime)
set_target_properties(furrow_injected_fault PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
foreach(kind controller estimator)
  furrow_add_plugin(faulty_${kind} SOURCES faulty_${kind}.cpp LIBRARIES furrow_injected_fault
    OUTPUT_DIRECTORY "${FURROW_TEST_PLUGIN_DIR}" NO_INSTALL)
endforeach()
