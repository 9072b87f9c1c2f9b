# examples/vehicle_emulator: furrow-vehicle-emulator, the simulated vehicle behind the UDP wire protocol.
add_executable(furrow-vehicle-emulator
  src/main.cpp src/emulator_options.cpp src/emulator_setup.cpp src/vehicle_emulator.cpp)
target_link_libraries(furrow-vehicle-emulator PRIVATE
  furrow_sim_core furrow_udp_protocol furrow_udp_net Furrow::runtime)
set_target_properties(furrow-vehicle-emulator PROPERTIES
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS furrow-vehicle-emulator RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
