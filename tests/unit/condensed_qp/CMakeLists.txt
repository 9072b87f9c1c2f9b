# tests/unit/condensed_qp: the dual active-set solver for condensed QPs (core/ocp condensed_active_set_qp).
furrow_add_test(condensed_active_set_qp_test SOURCES condensed_active_set_qp_test.cpp
  LIBRARIES Furrow::ocp)
