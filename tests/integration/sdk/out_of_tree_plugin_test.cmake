# Run with cmake -P. Installs the Furrow build tree into a fresh prefix, checks the SDK's
# layout, configures and builds examples/pure_pursuit on its own against that prefix with
# find_package(furrow), installs it into a second prefix, and has the installed `furrow`
# describe the freshly built plugin. Then builds the example and examples/qp_solve for the host
# CPU (-march=native): the package's pinned Eigen alignment makes both agree with the SDK, and
# the same program with the pin removed is refused by its ABI check instead of crashing.
#
# Inputs: FURROW_BUILD_DIR, EXAMPLE_SOURCE_DIR, PROGRAM_SOURCE_DIR, WORK_DIR, GENERATOR,
# CXX_COMPILER, BUILD_TYPE.
foreach(input FURROW_BUILD_DIR EXAMPLE_SOURCE_DIR PROGRAM_SOURCE_DIR WORK_DIR GENERATOR
    CXX_COMPILER)
  if(NOT DEFINED ${input})
    message(FATAL_ERROR "out_of_tree_plugin_test.cmake: -D${input}=... is required")
  endif()
endforeach()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()

set(prefix "${WORK_DIR}/prefix")
set(example_build "${WORK_DIR}/build")
set(example_prefix "${WORK_DIR}/example_prefix")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# Runs a command; fails the test with its output unless it exits with 0.
function(run_step name)
  execute_process(COMMAND ${ARGN}
    RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE error)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${name} failed (${result}):\n${ARGN}\n${output}\n${error}")
  endif()
  set(step_output "${output}" PARENT_SCOPE)
endfunction()

# Fails unless `library` resolves libfurrow_runtime.so.0 from its own RUNPATH to `expected_dir`
# (no search directories are given, so the system paths and RUNPATH are all there is).
function(expect_runtime_resolved library expected_dir)
  file(GET_RUNTIME_DEPENDENCIES LIBRARIES "${library}"
    RESOLVED_DEPENDENCIES_VAR resolved UNRESOLVED_DEPENDENCIES_VAR unresolved)
  foreach(dependency IN LISTS resolved)
    if(dependency MATCHES "/libfurrow_runtime\\.so")
      get_filename_component(directory "${dependency}" DIRECTORY)
      file(REAL_PATH "${directory}" directory)
      file(REAL_PATH "${expected_dir}" expected)
      if(NOT directory STREQUAL expected)
        message(FATAL_ERROR "${library} resolves the runtime in ${directory}, not ${expected}")
      endif()
      return()
    endif()
  endforeach()
  message(FATAL_ERROR "${library} does not resolve libfurrow_runtime (unresolved: ${unresolved})")
endfunction()

function(expect_file path)
  if(NOT EXISTS "${path}")
    message(FATAL_ERROR "expected ${path} after install; it is missing")
  endif()
endfunction()

# 1. Install the SDK.
run_step("cmake --install" "${CMAKE_COMMAND}" --install "${FURROW_BUILD_DIR}" --prefix "${prefix}")
foreach(relative
    bin/furrow
    lib/libfurrow_runtime.so lib/libfurrow_reference.so lib/libfurrow_ocp.so
    lib/furrow/plugins/libfurrow_pure_pursuit.so
    include/furrow/runtime/abi.hpp include/furrow/runtime/plugin.hpp
    include/furrow/model/adaptive_kinematic_model.hpp include/furrow/reference/reference.hpp
    include/furrow/ocp/ocp_qp.hpp
    lib/cmake/furrow/furrowConfig.cmake lib/cmake/furrow/furrowConfigVersion.cmake
    lib/cmake/furrow/furrowTargets.cmake lib/cmake/furrow/FurrowPlugin.cmake
    share/furrow/docs/plugin-guide.md)
  expect_file("${prefix}/${relative}")
endforeach()
expect_runtime_resolved("${prefix}/lib/furrow/plugins/libfurrow_pure_pursuit.so" "${prefix}/lib")
# The in-tree copy of the example must not be what gets described below.
file(REMOVE "${prefix}/lib/furrow/plugins/libfurrow_pure_pursuit.so")

# The installed binary runs from its own RPATH: no build tree on any library path.
set(clean_env "${CMAKE_COMMAND}" -E env --unset=LD_LIBRARY_PATH --unset=FURROW_PLUGIN_PATH)
run_step("installed furrow --version" ${clean_env} "${prefix}/bin/furrow" --version)
if(NOT step_output MATCHES "^furrow [0-9]+\\.[0-9]+\\.[0-9]+")
  message(FATAL_ERROR "furrow --version printed an unexpected line:\n${step_output}")
endif()

# 2. Configure and build the example on its own, against the prefix only.
run_step("configure the example"
  "${CMAKE_COMMAND}" -S "${EXAMPLE_SOURCE_DIR}" -B "${example_build}" -G "${GENERATOR}"
  "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
  "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_INSTALL_PREFIX=${example_prefix}")
file(READ "${example_build}/CMakeCache.txt" cache)
string(REGEX MATCH "furrow_DIR:PATH=([^\n]*)" found_line "${cache}")
if(NOT CMAKE_MATCH_1 STREQUAL "${prefix}/lib/cmake/furrow")
  message(FATAL_ERROR "find_package(furrow) used '${CMAKE_MATCH_1}', not the test prefix")
endif()
run_step("build the example" "${CMAKE_COMMAND}" --build "${example_build}" -j 2)
set(plugin "${example_build}/libfurrow_pure_pursuit.so")
if(NOT EXISTS "${plugin}")
  message(FATAL_ERROR "the example's build produced no ${plugin}")
endif()

# 3. The installed furrow loads and documents it (descriptor, ABI check, schema).
run_step("furrow describe pure_pursuit"
  "${CMAKE_COMMAND}" -E env --unset=LD_LIBRARY_PATH "FURROW_PLUGIN_PATH=${example_build}"
  "${prefix}/bin/furrow" describe pure_pursuit)
set(description "${step_output}")
foreach(expected
    "pure_pursuit 1.0.0 (controller)"
    "${plugin}"
    "lookahead_min_m  (real, m)"
    "lookahead_time_s  (real, s)"
    "trailer_cross_track_gain_rad_per_m  (real, rad/m)"
    "along_track_kp_per_s  (real, 1/s)"
    "along_track_ki_per_s2  (real, 1/s^2)"
    "speed_correction_max_mps  (real, m/s)"
    "search_window_s  (real, s)"
    "search_step_s  (real, s)"
    "use_traction_estimates  (boolean)")
  string(FIND "${description}" "${expected}" position)
  if(position EQUAL -1)
    message(FATAL_ERROR "furrow describe pure_pursuit lacks '${expected}':\n${description}")
  endif()
endforeach()

# 4. Installing the example puts it where an installed furrow looks, and it still resolves
#    the runtime from there ($ORIGIN/../.. or the SDK's lib directory).
run_step("install the example" "${CMAKE_COMMAND}" --install "${example_build}")
set(installed_plugin "${example_prefix}/lib/furrow/plugins/libfurrow_pure_pursuit.so")
expect_file("${installed_plugin}")
expect_runtime_resolved("${installed_plugin}" "${prefix}/lib")
run_step("furrow describe the installed example"
  ${clean_env} "${prefix}/bin/furrow" describe "${installed_plugin}")
string(FIND "${step_output}" "pure_pursuit 1.0.0 (controller)" position)
if(position EQUAL -1)
  message(FATAL_ERROR "describing ${installed_plugin} printed:\n${step_output}")
endif()

# 5. The package exports Eigen's alignment as the SDK was built with it.
file(READ "${prefix}/lib/cmake/furrow/furrowTargets.cmake" targets)
if(NOT targets MATCHES "EIGEN_MAX_ALIGN_BYTES=([0-9]+)")
  message(FATAL_ERROR "furrowTargets.cmake carries no EIGEN_MAX_ALIGN_BYTES definition")
endif()
set(sdk_alignment "${CMAKE_MATCH_1}")
if(NOT targets MATCHES "EIGEN_MAX_STATIC_ALIGN_BYTES=${sdk_alignment}")
  message(FATAL_ERROR "furrowTargets.cmake pins EIGEN_MAX_STATIC_ALIGN_BYTES differently")
endif()
if(NOT targets MATCHES "EIGEN_MALLOC_ALREADY_ALIGNED=[01]")
  message(FATAL_ERROR "furrowTargets.cmake carries no EIGEN_MALLOC_ALREADY_ALIGNED definition")
endif()

# Configures and builds `source` in `build` against the prefix with `flags` as CMAKE_CXX_FLAGS.
function(build_against_sdk name source build flags)
  run_step("configure ${name}"
    "${CMAKE_COMMAND}" -S "${source}" -B "${build}" -G "${GENERATOR}"
    "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_CXX_FLAGS=${flags}")
  run_step("build ${name}" "${CMAKE_COMMAND}" --build "${build}" -j 2)
endfunction()

# 6. A plugin built for the host CPU loads into the SDK's furrow: same fingerprint.
build_against_sdk("the example for the host CPU" "${EXAMPLE_SOURCE_DIR}"
  "${WORK_DIR}/native_plugin" "-march=native")
run_step("furrow describe the host-CPU example"
  ${clean_env} "${prefix}/bin/furrow" describe "${WORK_DIR}/native_plugin/libfurrow_pure_pursuit.so")
string(FIND "${step_output}" "pure_pursuit 1.0.0 (controller)" position)
if(position EQUAL -1)
  message(FATAL_ERROR "describing the host-CPU example printed:\n${step_output}")
endif()

# 7. A program built for the host CPU solves a QP whose matrices the library allocated.
build_against_sdk("qp_solve for the host CPU" "${PROGRAM_SOURCE_DIR}"
  "${WORK_DIR}/native_program" "-march=native")
run_step("qp_solve for the host CPU" ${clean_env} "${WORK_DIR}/native_program/furrow_qp_solve")
if(NOT step_output MATCHES "^status converged iterations [0-9]+ kkt ")
  message(FATAL_ERROR "qp_solve printed:\n${step_output}")
endif()

# 8. Negative control: the same program with the pin replaced by another alignment is refused
#    by check_sdk_abi() (exit 2, both fingerprints named) before it makes an SDK object.
if(sdk_alignment EQUAL 16)
  set(foreign_alignment 32)
else()
  set(foreign_alignment 16)
endif()
build_against_sdk("qp_solve with another Eigen alignment" "${PROGRAM_SOURCE_DIR}"
  "${WORK_DIR}/foreign_program"
  "-march=native -UEIGEN_MAX_ALIGN_BYTES -UEIGEN_MAX_STATIC_ALIGN_BYTES -DEIGEN_MAX_ALIGN_BYTES=${foreign_alignment} -DEIGEN_MAX_STATIC_ALIGN_BYTES=${foreign_alignment}")
execute_process(COMMAND ${clean_env} "${WORK_DIR}/foreign_program/furrow_qp_solve"
  RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE error)
if(NOT result EQUAL 2 OR NOT error MATCHES
    "ABI mismatch: this code was built for \"[^\"]*heap-align-${foreign_alignment};[^\"]*\" but the Furrow SDK is \"[^\"]*heap-align-${sdk_alignment};")
  message(FATAL_ERROR "qp_solve with alignment ${foreign_alignment} was not refused "
    "(${result}):\n${output}\n${error}")
endif()

# 9. Where the host CPU has vectors wider than 16 bytes, pinning the alignments without the
#    allocator is not enough (Eigen then allocates aligned blocks of its own that the SDK's
#    plain malloc'ed ones are freed as): the check refuses that program too.
execute_process(COMMAND "${CXX_COMPILER}" -march=native -dM -E -x c++ /dev/null
  OUTPUT_VARIABLE native_macros)
if(native_macros MATCHES "#define __AVX__ " AND targets MATCHES "EIGEN_MALLOC_ALREADY_ALIGNED=1")
  build_against_sdk("qp_solve without the pinned allocator" "${PROGRAM_SOURCE_DIR}"
    "${WORK_DIR}/unpinned_allocator" "-march=native -UEIGEN_MALLOC_ALREADY_ALIGNED")
  execute_process(COMMAND ${clean_env} "${WORK_DIR}/unpinned_allocator/furrow_qp_solve"
    RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE error)
  if(NOT result EQUAL 2 OR NOT error MATCHES "built for \"[^\"]*;heap-aligned-[0-9]+\" but the Furrow SDK is \"[^\"]*;heap-malloc\"")
    message(FATAL_ERROR "qp_solve without the pinned allocator was not refused "
      "(${result}):\n${output}\n${error}")
  endif()
endif()
message(STATUS "SDK install, out-of-tree build and describe, host-CPU builds: ok")
