# tests/unit/model: eq. (1) and eq. (5) against hand-computed values, AutoDiff and the sign convention.
furrow_add_test(adaptive_kinematic_model_test
  SOURCES adaptive_kinematic_model_test.cpp
  LIBRARIES Furrow::model)
