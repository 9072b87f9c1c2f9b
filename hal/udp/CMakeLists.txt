# hal/udp: the real vehicle's gateway over UDP (wire protocol codec, driver plugin "udp") and its emulator.

# The packet MAC of wire protocol v2: libsodium's crypto_auth (HMAC-SHA-512-256).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET GLOBAL libsodium)

# The wire protocol: encode/decode of sensor and command packets (v1 with a CRC, v2 with a
# MAC); no sockets, no runtime.
add_library(furrow_udp_protocol STATIC src/codec.cpp src/packet_layout.cpp
  src/authenticated_codec.cpp src/link_key.cpp)
target_include_directories(furrow_udp_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(furrow_udp_protocol PUBLIC Furrow::model PkgConfig::SODIUM)

# Key files and the key_file / insecure parameters, shared by the driver and the emulator.
add_library(furrow_udp_security STATIC src/link_security.cpp)
target_link_libraries(furrow_udp_security PUBLIC furrow_udp_protocol Furrow::runtime)
set_target_properties(furrow_udp_protocol PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# Sockets and endpoints, shared by the driver and the emulator.
add_library(furrow_udp_net STATIC src/udp_socket.cpp)
target_include_directories(furrow_udp_net PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The driver's classes: parameters, sequence filter, the Hardware implementation.
add_library(furrow_udp_core STATIC src/udp_settings.cpp src/sensor_packet_filter.cpp
  src/udp_vehicle.cpp)
target_link_libraries(furrow_udp_core PUBLIC furrow_udp_protocol furrow_udp_security
  furrow_udp_net Furrow::runtime)

set_target_properties(furrow_udp_net furrow_udp_security furrow_udp_core PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

furrow_add_plugin(udp SOURCES src/udp_plugin.cpp LIBRARIES furrow_udp_core)

# The emulator lives with the examples; it needs the sim's plant (hal/sim, configured first).
add_subdirectory(${PROJECT_SOURCE_DIR}/examples/vehicle_emulator
  ${CMAKE_CURRENT_BINARY_DIR}/vehicle_emulator)
