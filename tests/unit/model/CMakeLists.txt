# tests/unit/model: eq. (1) and eq. (5) against hand-computed values, AutoDiff and the sign convention.
furrow_add_test(adaptive_kinematic_model_test
  SOURCES adaptive_kinematic_model_test.cpp
  LIBRARIES Furrow::model)
furrow_add_test(trigonometry_test
  SOURCES trigonometry_test.cpp
  LIBRARIES Furrow::model)
furrow_add_test(actuator_response_test
  SOURCES actuator_response_test.cpp
  LIBRARIES Furrow::model)
