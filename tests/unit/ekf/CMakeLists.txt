# tests/unit/ekf: the ISL-LMPC extended Kalman filter, driven directly and through its plugin class.
foreach(contract consistency)
  furrow_add_test(ekf_${contract}_test
    SOURCES ekf_${contract}_test.cpp
    LIBRARIES furrow_ekf_core
    LABELS ekf
    TIMEOUT 120)
endforeach()
