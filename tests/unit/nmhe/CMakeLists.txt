# tests/unit/nmhe: the MHE engine additions in core/ocp and the "nmhe" estimator plugin.
furrow_add_test(nmhe_mhe_matches_kalman_filter_test
  SOURCES mhe_matches_kalman_filter_test.cpp
  LIBRARIES furrow_nmhe_core
  LABELS nmhe
  TIMEOUT 120)

furrow_add_test(nmhe_mhe_recursive_qp_test
  SOURCES mhe_recursive_qp_test.cpp
  LIBRARIES Furrow::ocp
  LABELS nmhe
  TIMEOUT 120)

furrow_add_test(nmhe_mhe_factorises_before_the_data_test
  SOURCES mhe_factorises_before_the_data_test.cpp
  LIBRARIES Furrow::ocp
  LABELS nmhe
  TIMEOUT 120)

furrow_add_test(nmhe_link_yaw_model_test
  SOURCES nmhe_link_yaw_model_test.cpp
  LIBRARIES Furrow::ocp
  LABELS nmhe
  TIMEOUT 60)

# Closed on the simulated vehicle.
foreach(contract
    learns_traction
    tick_path
    estimator_plugin
    survives_gnss_faults
    gates_gnss_outliers
    holds_traction_on_straights
    holds_the_learnt_kappa
    relearns_kappa_on_new_ground
    lets_an_unexcited_eta_follow_kappa)
  furrow_add_test(nmhe_${contract}_test
    SOURCES nmhe_${contract}_test.cpp
    LIBRARIES furrow_nmhe_core furrow_sim_core
    LABELS nmhe
    TIMEOUT 120)
endforeach()

# The split feedback against the unsplit one, on the simulated vehicle.
furrow_add_test(nmhe_deferred_window_publishes_the_full_solve_test
  SOURCES nmhe_deferred_window_publishes_the_full_solve_test.cpp
  LIBRARIES furrow_nmhe_core furrow_sim_core
  LABELS nmhe
  TIMEOUT 120)
