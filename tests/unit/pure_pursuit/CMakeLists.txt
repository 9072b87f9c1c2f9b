# tests/unit/pure_pursuit: the example controller's path queries and control laws, in closed loop.
set(PURE_PURSUIT_SOURCE_DIR "${PROJECT_SOURCE_DIR}/examples/pure_pursuit/src")

furrow_add_test(pure_pursuit_reference_path_test
  SOURCES reference_path_test.cpp "${PURE_PURSUIT_SOURCE_DIR}/reference_path.cpp"
  LIBRARIES Furrow::reference)
furrow_add_test(pure_pursuit_controller_test
  SOURCES
    pure_pursuit_controller_test.cpp
    "${PURE_PURSUIT_SOURCE_DIR}/pure_pursuit_controller.cpp"
    "${PURE_PURSUIT_SOURCE_DIR}/reference_path.cpp"
  LIBRARIES Furrow::runtime)
furrow_add_test(pure_pursuit_tick_allocation_test
  SOURCES
    pure_pursuit_tick_allocation_test.cpp
    "${PURE_PURSUIT_SOURCE_DIR}/pure_pursuit_controller.cpp"
    "${PURE_PURSUIT_SOURCE_DIR}/reference_path.cpp"
  LIBRARIES Furrow::runtime)

foreach(test_target
    pure_pursuit_reference_path_test pure_pursuit_controller_test pure_pursuit_tick_allocation_test)
  if(TARGET ${test_target})
    target_include_directories(${test_target} PRIVATE "${PURE_PURSUIT_SOURCE_DIR}")
  endif()
endforeach()
