# hal/sim: the simulated tractor-trailer (plant, actuators, traction, sensors) as hardware plugin "sim".

# The physics and sensor models; they know the vehicle model, not the plugin runtime.
add_library(furrow_sim_plant STATIC
  src/lagged_actuator.cpp
  src/traction_profile.cpp
  src/tractor_trailer_plant.cpp
  src/gaussian_source.cpp
  src/measurement_noise.cpp
  src/gnss_schedule.cpp
  src/fault_injector.cpp)
target_include_directories(furrow_sim_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(furrow_sim_plant PUBLIC Furrow::model)

# The plugin's parameters and the Hardware implementation over the plant.
add_library(furrow_sim_core STATIC
  src/settings_reader.cpp
  src/fault_config.cpp
  src/sim_config.cpp
  src/simulated_vehicle.cpp)
target_link_libraries(furrow_sim_core PUBLIC furrow_sim_plant Furrow::runtime Furrow::reference)

set_target_properties(furrow_sim_plant furrow_sim_core PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

furrow_add_plugin(sim SOURCES src/sim_plugin.cpp LIBRARIES furrow_sim_core)
