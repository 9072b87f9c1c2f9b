# tests/unit/runtime: the control loop against test doubles (preparations, watchdogs, stop),
# its parts alone (tick executor, log table, run metrics, termination) and ManagedPlugin.
set(RUNTIME_PRIVATE_INCLUDE "${PROJECT_SOURCE_DIR}/core/runtime/src")
furrow_add_test(control_loop_test
  SOURCES parallel_preparation_test.cpp sensor_timeout_test.cpp sensor_watchdog_test.cpp
          phase_deadline_test.cpp stop_request_test.cpp realtime_scheduling_test.cpp
          preparation_worker_test.cpp control_request_test.cpp
  LIBRARIES Furrow::runtime Threads::Threads
  TIMEOUT 120)
furrow_add_test(control_loop_parts_test
  SOURCES tick_executor_test.cpp loop_log_test.cpp loop_metrics_test.cpp
          run_termination_test.cpp controller_chain_test.cpp bumpless_transfer_test.cpp
          command_check_test.cpp
  LIBRARIES Furrow::runtime Threads::Threads
  TIMEOUT 60)
furrow_add_test(plugin_containment_test
  SOURCES plugin_containment_test.cpp terminate_safe_stop_test.cpp fallback_limits_test.cpp
  LIBRARIES Furrow::runtime Threads::Threads
  TIMEOUT 60)
furrow_add_test(managed_plugin_test SOURCES managed_plugin_test.cpp
  LIBRARIES Furrow::runtime TIMEOUT 60)
furrow_add_test(control_loop_allocation_test SOURCES control_loop_allocation_test.cpp
  LIBRARIES Furrow::runtime Threads::Threads TIMEOUT 60)
foreach(target control_loop_test control_loop_parts_test plugin_containment_test)
  if(TARGET ${target})
    target_include_directories(${target} PRIVATE "${RUNTIME_PRIVATE_INCLUDE}")
  endif()
endforeach()
furrow_add_test(envelope_metrics_test SOURCES envelope_metrics_test.cpp gnss_outage_recovery_test.cpp
  LIBRARIES Furrow::runtime TIMEOUT 60)
furrow_add_test(sweep_plan_test SOURCES sweep_plan_test.cpp sweep_glance_test.cpp LIBRARIES Furrow::runtime TIMEOUT 60)
if(TARGET sweep_plan_test)
  target_include_directories(sweep_plan_test PRIVATE "${RUNTIME_PRIVATE_INCLUDE}")
endif()
# The run's output files: directory, log rows, atomic summary (core/runtime/src/run_directory).
furrow_add_test(run_output_files_test SOURCES run_directory_test.cpp csv_log_writer_test.cpp
  LIBRARIES Furrow::runtime TIMEOUT 60)
if(TARGET run_output_files_test)
  target_include_directories(run_output_files_test PRIVATE "${RUNTIME_PRIVATE_INCLUDE}")
endif()
furrow_add_test(time_distribution_test SOURCES time_distribution_test.cpp
  LIBRARIES Furrow::runtime TIMEOUT 60)
