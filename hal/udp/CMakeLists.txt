# hal/udp: the real vehicle's gateway over UDP (wire protocol codec, driver plugin "udp") and its emulator.

# The wire protocol: encode/decode of sensor and command packets; no sockets, no runtime.
add_library(furrow_udp_protocol STATIC src/codec.cpp)
target_include_directories(furrow_udp_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(furrow_udp_protocol PUBLIC Furrow::model)
set_target_properties(furrow_udp_protocol PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
