# hal/replay: a recorded log.csv played back. Hardware plugin "replay" serves its measurements
# (open loop); "replay_commands" (controller) and "replay_estimates" (estimator) serve its
# commands and estimates, so any estimator runs on recorded data and any controller on
# recorded estimates.

add_library(furrow_replay_core STATIC src/recorded_log.cpp src/replay_columns.cpp
  src/replay_hardware.cpp src/replay_commands.cpp src/replay_estimates.cpp)
target_include_directories(furrow_replay_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(furrow_replay_core PUBLIC Furrow::runtime)
set_target_properties(furrow_replay_core PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

furrow_add_plugin(replay SOURCES src/replay_plugin.cpp LIBRARIES furrow_replay_core)
furrow_add_plugin(replay_commands SOURCES src/replay_commands_plugin.cpp
  LIBRARIES furrow_replay_core)
furrow_add_plugin(replay_estimates SOURCES src/replay_estimates_plugin.cpp
  LIBRARIES furrow_replay_core)
