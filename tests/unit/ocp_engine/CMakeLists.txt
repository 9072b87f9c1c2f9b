# tests/unit/ocp_engine: integrator sensitivities, RTI QP assembly, RTI vs Ipopt, no allocation.
furrow_add_test(rk4_sensitivities_test SOURCES rk4_sensitivities_test.cpp LIBRARIES Furrow::ocp)
furrow_add_test(rti_qp_assembly_test SOURCES rti_qp_assembly_test.cpp LIBRARIES Furrow::ocp)
furrow_add_test(rti_converges_to_ipopt_test SOURCES rti_converges_to_ipopt_test.cpp
  LIBRARIES Furrow::ocp)
furrow_add_test(rti_allocation_free_test SOURCES rti_allocation_free_test.cpp LIBRARIES Furrow::ocp)
furrow_add_test(rti_warm_start_test SOURCES rti_warm_start_test.cpp LIBRARIES Furrow::ocp)
furrow_add_test(rti_prepared_feedback_test SOURCES rti_prepared_feedback_test.cpp
  LIBRARIES Furrow::ocp)
