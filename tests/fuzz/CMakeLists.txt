# tests/fuzz: libFuzzer targets for the parsers of untrusted input (config files, CSV
# references, the vehicle side's and the gateway side's packet decoders) and their inputs:
# corpus/<target>/ seeds each target, regressions/<target>/ keeps every crash ever found.
#
# FURROW_FUZZ=ON (preset `fuzz`, clang-14): each target is a libFuzzer binary, run by ctest for
# FURROW_FUZZ_SECONDS. Any other build: a plain GTest per target replays both directories.
set(FURROW_FUZZ_SECONDS 60 CACHE STRING "How long ctest runs each fuzz target (fuzz preset)")
set(fuzz_libraries_config_loader Furrow::runtime furrow_sim_core)
set(fuzz_libraries_csv_reference Furrow::reference)
set(fuzz_libraries_udp_sensor_decode furrow_udp_protocol)
set(fuzz_libraries_udp_command_decode furrow_udp_protocol)
set(fuzz_suite_config_loader ConfigLoaderFuzzReplay)
set(fuzz_suite_csv_reference CsvReferenceFuzzReplay)
set(fuzz_suite_udp_sensor_decode UdpSensorDecodeFuzzReplay)
set(fuzz_suite_udp_command_decode UdpCommandDecodeFuzzReplay)

if(FURROW_FUZZ)
  add_custom_target(furrow_fuzzers)
endif()
foreach(target config_loader csv_reference udp_sensor_decode udp_command_decode)
  set(corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}")
  set(regressions "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}")
  if(FURROW_FUZZ)
    set(binary fuzz_${target})
    add_executable(${binary} ${target}_fuzz.cpp)
    target_link_libraries(${binary} PRIVATE ${fuzz_libraries_${target}})
    target_link_options(${binary} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${binary} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
    add_dependencies(furrow_fuzzers ${binary})
    # New inputs go to the build tree (libFuzzer writes to the first directory); the committed
    # corpus and regressions only seed it. A crash is written to artifacts/<target>/.
    set(work "${PROJECT_BINARY_DIR}/fuzz/work/${target}")
    set(artifacts "${PROJECT_BINARY_DIR}/fuzz/artifacts/${target}/")
    file(MAKE_DIRECTORY "${work}" "${artifacts}")
    add_test(NAME fuzz_${target}
      COMMAND ${binary} -max_total_time=${FURROW_FUZZ_SECONDS} -seed=1 -timeout=10
              -rss_limit_mb=2048 -artifact_prefix=${artifacts} ${work} ${corpus} ${regressions})
    math(EXPR fuzz_timeout "${FURROW_FUZZ_SECONDS} + 120")
    set_tests_properties(fuzz_${target} PROPERTIES TIMEOUT ${fuzz_timeout} LABELS fuzz)
  else()
    furrow_add_test(fuzz_${target}_replay_test SOURCES ${target}_fuzz.cpp fuzz_replay_test.cpp
      LIBRARIES ${fuzz_libraries_${target}} LABELS fuzz TIMEOUT 120)
    if(TARGET fuzz_${target}_replay_test)
      target_compile_definitions(fuzz_${target}_replay_test PRIVATE FURROW_FUZZ_TARGET="${target}"
        FURROW_FUZZ_SUITE=${fuzz_suite_${target}})
    endif()
  endif()
endforeach()
