# tests/integration/compare: `furrow compare`, `furrow plot` and replay of a recorded run, end to
# end through the binary and the installed scripts.
furrow_add_test(furrow_compare_test SOURCES compare_test.cpp results_test_support.cpp
  ../run/process.cpp TIMEOUT 300)
furrow_add_test(furrow_plot_test SOURCES plot_test.cpp results_test_support.cpp
  ../run/process.cpp TIMEOUT 300)
furrow_add_test(furrow_replay_run_test SOURCES replay_run_test.cpp results_test_support.cpp
  ../run/process.cpp TIMEOUT 300)
foreach(test furrow_compare_test furrow_plot_test furrow_replay_run_test)
  if(TARGET ${test})
    target_include_directories(${test} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../run")
  endif()
endforeach()
