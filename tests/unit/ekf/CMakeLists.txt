# tests/unit/ekf: the ISL-LMPC extended Kalman filter, driven directly and through its plugin class.
foreach(contract
    discrete_model
    consistency
    rejects_outliers
    dead_reckons_through_dropout
    measurement_handling
    estimator_plugin
    tick_path
    estimates_traction
    traction_projection)
  furrow_add_test(ekf_${contract}_test
    SOURCES ekf_${contract}_test.cpp
    LIBRARIES furrow_ekf_core
    LABELS ekf
    TIMEOUT 120)
endforeach()

# Loads the built module through the runtime's loader.
furrow_add_test(ekf_plugin_loading_test
  SOURCES ekf_plugin_loading_test.cpp
  LIBRARIES furrow_ekf_core
  LABELS ekf
  TIMEOUT 60)
if(TARGET ekf_plugin_loading_test)
  add_dependencies(ekf_plugin_loading_test furrow_plugin_ekf)
endif()
