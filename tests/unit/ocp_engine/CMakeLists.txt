# tests/unit/ocp_engine: integrator sensitivities, RTI QP assembly, RTI vs Ipopt, no allocation.
furrow_add_test(rk4_sensitivities_test SOURCES rk4_sensitivities_test.cpp LIBRARIES Furrow::ocp)
