# tests/unit/udp: the wire codec, its CRC, its robustness, and the udp driver on loopback.
# The decoders' fuzz targets are in tests/fuzz.
furrow_add_test(udp_crc32_test SOURCES crc32_test.cpp LIBRARIES furrow_udp_protocol)
furrow_add_test(udp_codec_test SOURCES codec_test.cpp LIBRARIES furrow_udp_protocol)
furrow_add_test(udp_codec_robustness_test SOURCES codec_robustness_test.cpp
  LIBRARIES furrow_udp_protocol)
furrow_add_test(udp_authenticated_codec_test SOURCES authenticated_codec_test.cpp
  LIBRARIES furrow_udp_protocol)

furrow_add_test(udp_sensor_packet_filter_test SOURCES sensor_packet_filter_test.cpp
  LIBRARIES furrow_udp_core)
furrow_add_test(udp_sensor_session_gate_test SOURCES sensor_session_gate_test.cpp
  LIBRARIES furrow_udp_core)
furrow_add_test(udp_vehicle_test SOURCES udp_vehicle_test.cpp LIBRARIES furrow_udp_core)
furrow_add_test(udp_link_authentication_test SOURCES udp_link_authentication_test.cpp
  LIBRARIES furrow_udp_core)
furrow_add_test(udp_link_key_file_test SOURCES link_key_file_test.cpp LIBRARIES furrow_udp_core)
furrow_add_test(udp_tick_allocation_test SOURCES udp_tick_allocation_test.cpp
  LIBRARIES furrow_udp_core)

# The emulator's command line, setup and command watchdog.
furrow_add_test(udp_emulator_command_line_test SOURCES emulator_command_line_test.cpp
  LIBRARIES furrow_vehicle_emulator_core)
furrow_add_test(udp_command_watchdog_test SOURCES command_watchdog_test.cpp
  LIBRARIES furrow_vehicle_emulator_core)
furrow_add_test(udp_command_gate_test SOURCES command_gate_test.cpp
  LIBRARIES furrow_vehicle_emulator_core)
