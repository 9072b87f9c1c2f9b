# Unit tests of the OCP QP solvers (riccati_ipm, sparse_ipm), the KKT yardstick and the QP file.
furrow_add_test(furrow_qp_test
  SOURCES qp_solver_test.cpp qp_backends_agree_test.cpp kkt_residual_test.cpp qp_file_test.cpp
    sparse_ipm_kkt_test.cpp
  LIBRARIES Furrow::ocp TIMEOUT 120)
furrow_add_test(furrow_qp_allocation_test
  SOURCES qp_solve_allocation_test.cpp
  LIBRARIES Furrow::ocp Furrow::cholmod TIMEOUT 60)
furrow_add_test(furrow_qp_tolerance_sweep_test
  SOURCES qp_tolerance_sweep_test.cpp
  LIBRARIES Furrow::ocp TIMEOUT 120)
furrow_add_test(furrow_qp_recorder_test
  SOURCES qp_recorder_test.cpp
  LIBRARIES Furrow::ocp TIMEOUT 60)
furrow_add_test(furrow_qp_time_budget_test
  SOURCES qp_time_budget_test.cpp
  LIBRARIES Furrow::ocp TIMEOUT 60)
furrow_add_test(furrow_prepared_feedback_test
  SOURCES prepared_feedback_equals_interior_point_test.cpp
    active_set_correction_keeps_unchanged_stages_test.cpp
  LIBRARIES Furrow::ocp TIMEOUT 60)
