# tests/unit/udp: the wire codec, its CRC, its robustness, and the udp driver on loopback.
furrow_add_test(udp_crc32_test SOURCES crc32_test.cpp LIBRARIES furrow_udp_protocol)
furrow_add_test(udp_codec_test SOURCES codec_test.cpp LIBRARIES furrow_udp_protocol)
furrow_add_test(udp_codec_robustness_test SOURCES codec_robustness_test.cpp
  LIBRARIES furrow_udp_protocol)
furrow_add_test(udp_authenticated_codec_test SOURCES authenticated_codec_test.cpp
  LIBRARIES furrow_udp_protocol)

# The decoder's fuzz target: a libFuzzer binary when the compiler has -fsanitize=fuzzer,
# otherwise the same file with a main() that replays the seed corpus as a ctest.
if(FURROW_BUILD_TESTS)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer")
  check_cxx_source_compiles("
    #include <cstddef>
    #include <cstdint>
    extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
    FURROW_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  # The codec is compiled into the target itself, so the fuzzer's coverage instrumentation
  # reaches it.
  add_executable(udp_fuzz_decode fuzz_decode.cpp ${FURROW_UDP_DECODER_SOURCES})
  target_include_directories(udp_fuzz_decode PRIVATE ${PROJECT_SOURCE_DIR}/hal/udp/include)
  target_link_libraries(udp_fuzz_decode PRIVATE Furrow::model PkgConfig::SODIUM)
  set_target_properties(udp_fuzz_decode PROPERTIES RUNTIME_OUTPUT_DIRECTORY
    "${PROJECT_BINARY_DIR}/tests")
  set(corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus")
  if(FURROW_HAVE_LIBFUZZER)
    target_compile_options(udp_fuzz_decode PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(udp_fuzz_decode PRIVATE -fsanitize=fuzzer,address,undefined)
    # A short, bounded run keeps the ctest quick; new inputs go to the build tree's directory
    # (libFuzzer writes to the first one), the checked-in corpus only seeds it.
    set(work_corpus "${CMAKE_CURRENT_BINARY_DIR}/fuzz-corpus")
    file(MAKE_DIRECTORY "${work_corpus}")
    add_test(NAME udp_fuzz_decode
      COMMAND udp_fuzz_decode -runs=20000 -seed=1 "${work_corpus}" "${corpus}")
  else()
    target_compile_definitions(udp_fuzz_decode PRIVATE FURROW_FUZZ_REPLAY)
    add_test(NAME udp_fuzz_decode_replays_corpus COMMAND udp_fuzz_decode "${corpus}")
  endif()
endif()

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
