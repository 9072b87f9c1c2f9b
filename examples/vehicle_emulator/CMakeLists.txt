# examples/vehicle_emulator: furrow-vehicle-emulator, the simulated vehicle behind the UDP wire protocol.

# The emulator's classes (command line, setup, the real-time loop), also linked by its tests.
add_library(furrow_vehicle_emulator_core STATIC
  src/emulator_options.cpp src/emulator_setup.cpp src/command_gate.cpp src/vehicle_emulator.cpp)
target_include_directories(furrow_vehicle_emulator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(furrow_vehicle_emulator_core PUBLIC
  furrow_sim_core furrow_udp_protocol furrow_udp_security furrow_udp_net Furrow::runtime)

add_executable(furrow-vehicle-emulator src/main.cpp)
target_link_libraries(furrow-vehicle-emulator PRIVATE furrow_vehicle_emulator_core)
set_target_properties(furrow-vehicle-emulator PROPERTIES
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS furrow-vehicle-emulator RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
