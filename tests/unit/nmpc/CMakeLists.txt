# tests/unit/nmpc: the nmpc controller's schema, safety and diagnostics, and closed-loop tracking.
furrow_add_test(nmpc_controller_test SOURCES nmpc_controller_test.cpp LIBRARIES furrow_nmpc_core)
furrow_add_test(nmpc_closed_loop_test SOURCES nmpc_closed_loop_test.cpp LIBRARIES furrow_nmpc_core)
furrow_add_test(nmpc_actuator_model_test SOURCES nmpc_actuator_model_test.cpp LIBRARIES furrow_nmpc_core)
furrow_add_test(nmpc_qp_record_test SOURCES nmpc_qp_record_test.cpp LIBRARIES furrow_nmpc_core)
furrow_add_test(nmpc_qp_time_budget_test SOURCES nmpc_qp_time_budget_test.cpp LIBRARIES furrow_nmpc_core)
