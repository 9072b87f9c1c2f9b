# tests/unit/sim: the simulated vehicle's plant, actuators, traction, sensors and plugin contract.
furrow_add_test(sim_lagged_actuator_test SOURCES lagged_actuator_test.cpp
  LIBRARIES furrow_sim_plant)
furrow_add_test(sim_traction_profile_test SOURCES traction_profile_test.cpp
  LIBRARIES furrow_sim_plant)
furrow_add_test(sim_tractor_trailer_plant_test SOURCES tractor_trailer_plant_test.cpp
  LIBRARIES furrow_sim_plant)
furrow_add_test(sim_vehicle_test SOURCES sim_vehicle_test.cpp LIBRARIES furrow_sim_core)
furrow_add_test(sim_measurement_noise_test SOURCES measurement_noise_test.cpp
  LIBRARIES furrow_sim_plant)
furrow_add_test(sim_config_test SOURCES sim_config_test.cpp LIBRARIES furrow_sim_core)
furrow_add_test(sim_plugin_library_test SOURCES sim_plugin_library_test.cpp
  LIBRARIES Furrow::runtime Boost::filesystem ${CMAKE_DL_LIBS})
if(TARGET sim_plugin_library_test)
  add_dependencies(sim_plugin_library_test furrow_plugin_sim)
endif()
furrow_add_test(sim_tick_allocation_test SOURCES sim_tick_allocation_test.cpp
  LIBRARIES furrow_sim_core)
furrow_add_test(sim_config_file_test SOURCES sim_config_file_test.cpp LIBRARIES furrow_sim_core)
furrow_add_test(sim_forward_hitch_plant_test SOURCES forward_hitch_plant_test.cpp
  LIBRARIES furrow_sim_plant)
furrow_add_test(sim_fault_injection_test SOURCES sim_fault_injection_test.cpp
  LIBRARIES furrow_sim_core)
furrow_add_test(sim_fault_config_file_test SOURCES sim_fault_config_file_test.cpp
  LIBRARIES furrow_sim_core)
