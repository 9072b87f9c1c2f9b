# tests/unit/estimator_common: helpers shared by the estimator plugins.
furrow_add_test(estimator_common_chi_square_gate_test
  SOURCES chi_square_gate_test.cpp
  LIBRARIES furrow_estimator_common
  LABELS ekf nmhe
  TIMEOUT 60)
furrow_add_test(estimator_common_traction_excitation_test
  SOURCES traction_excitation_test.cpp
  LIBRARIES furrow_estimator_common
  LABELS ekf nmhe
  TIMEOUT 60)
