# tests/integration/field: field rehearsal, `furrow run` over udp against furrow-vehicle-emulator.
furrow_add_test(field_run_test SOURCES field_run_test.cpp child_process.cpp
  LIBRARIES furrow_udp_protocol furrow_udp_net TIMEOUT 120)
if(TARGET field_run_test)
  add_dependencies(field_run_test furrow furrow-vehicle-emulator furrow_plugin_udp
    furrow_plugin_ekf furrow_plugin_pure_pursuit furrow_plugin_nmhe furrow_plugin_nmpc)
endif()
