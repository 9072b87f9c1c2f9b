# Eigen's layout as this build makes it, pinned for the users of the installed package.
#
# EIGEN_MAX_ALIGN_BYTES (what Eigen assumes of heap blocks) and EIGEN_MAX_STATIC_ALIGN_BYTES
# (fixed-size members) follow the instruction set: 16 for the default x86-64 target, 32 with
# AVX, 64 with AVX-512 (-march=native on such a CPU); so does Eigen's allocator, which takes
# plain malloc only when the widest vector the compiler may use is 16 bytes wide
# (EIGEN_MALLOC_ALREADY_ALIGNED) and otherwise its own aligned blocks, which plain free()
# cannot release. Code that shares Eigen objects with the SDK's libraries must agree on all
# three, or memory allocated on one side is freed wrongly on the other. The build measures them
# with its own flags and exports them as INTERFACE compile definitions of furrow::model (which
# every SDK target links), so a consumer built with other flags gets the SDK's layout and
# allocator. Inside the tree every target is compiled with the same flags, so the definitions
# are added to the installed targets only.
#
# Sets FURROW_EIGEN_MAX_ALIGN_BYTES, FURROW_EIGEN_MAX_STATIC_ALIGN_BYTES and
# FURROW_EIGEN_MALLOC_ALREADY_ALIGNED.
function(furrow_measure_eigen_layout)
  # try_run sees CMAKE_CXX_FLAGS but not the directory's options (the sanitizers').
  get_directory_property(compile_options COMPILE_OPTIONS)
  get_directory_property(link_options LINK_OPTIONS)
  try_run(run_result compile_result
    "${CMAKE_BINARY_DIR}/furrow_eigen_layout"
    "${PROJECT_SOURCE_DIR}/cmake/probes/eigen_alignment.cpp"
    COMPILE_DEFINITIONS ${compile_options}
    LINK_OPTIONS ${link_options}
    LINK_LIBRARIES Eigen3::Eigen
    CXX_STANDARD 20
    COMPILE_OUTPUT_VARIABLE compile_output
    RUN_OUTPUT_VARIABLE layout)
  if(NOT compile_result OR NOT run_result EQUAL 0 OR NOT layout MATCHES "^([0-9]+);([0-9]+);([01])$")
    message(FATAL_ERROR "cannot measure Eigen's alignment with these flags "
      "(${CMAKE_CXX_FLAGS}): ${layout}\n${compile_output}")
  endif()
  set(FURROW_EIGEN_MAX_ALIGN_BYTES "${CMAKE_MATCH_1}" PARENT_SCOPE)
  set(FURROW_EIGEN_MAX_STATIC_ALIGN_BYTES "${CMAKE_MATCH_2}" PARENT_SCOPE)
  set(FURROW_EIGEN_MALLOC_ALREADY_ALIGNED "${CMAKE_MATCH_3}" PARENT_SCOPE)
endfunction()

furrow_measure_eigen_layout()
message(STATUS "Eigen layout pinned for SDK users: EIGEN_MAX_ALIGN_BYTES="
  "${FURROW_EIGEN_MAX_ALIGN_BYTES}, EIGEN_MAX_STATIC_ALIGN_BYTES="
  "${FURROW_EIGEN_MAX_STATIC_ALIGN_BYTES}, EIGEN_MALLOC_ALREADY_ALIGNED="
  "${FURROW_EIGEN_MALLOC_ALREADY_ALIGNED}")
