# tests/unit/lmpc: the ISL-LMPC's transforms, linear model, QP and controller (plugins/controllers/lmpc).
furrow_add_test(lmpc_linear_model_test SOURCES linear_model_test.cpp LIBRARIES furrow_lmpc_core)
furrow_add_test(lmpc_transform_test SOURCES transform_test.cpp LIBRARIES furrow_lmpc_core)
furrow_add_test(lmpc_linearisation_accuracy_test SOURCES linearisation_accuracy_test.cpp
  LIBRARIES furrow_lmpc_core)
furrow_add_test(lmpc_controller_test SOURCES lmpc_controller_test.cpp
  LIBRARIES furrow_lmpc_core Furrow::reference)
furrow_add_test(lmpc_tick_path_test SOURCES lmpc_tick_path_test.cpp
  LIBRARIES furrow_lmpc_core Furrow::reference)
furrow_add_test(lmpc_split_condensed_qp_test SOURCES split_condensed_qp_test.cpp
  LIBRARIES furrow_lmpc_core)
furrow_add_test(lmpc_actuator_observer_test SOURCES actuator_observer_test.cpp
  LIBRARIES furrow_lmpc_core)
