# tests/unit/runtime: the control loop against test doubles (preparations, watchdogs, stop).
set(RUNTIME_PRIVATE_INCLUDE "${PROJECT_SOURCE_DIR}/core/runtime/src")
furrow_add_test(control_loop_test
  SOURCES parallel_preparation_test.cpp sensor_timeout_test.cpp sensor_watchdog_test.cpp
          phase_deadline_test.cpp stop_request_test.cpp realtime_scheduling_test.cpp
          preparation_worker_test.cpp control_request_test.cpp
  LIBRARIES Furrow::runtime Threads::Threads
  TIMEOUT 120)
furrow_add_test(control_loop_allocation_test SOURCES control_loop_allocation_test.cpp
  LIBRARIES Furrow::runtime Threads::Threads TIMEOUT 60)
if(TARGET control_loop_test)
  target_include_directories(control_loop_test PRIVATE "${RUNTIME_PRIVATE_INCLUDE}")
endif()
