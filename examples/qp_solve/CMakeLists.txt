# examples/qp_solve: a program that links the SDK's QP solvers (furrow::ocp) directly.
#
# Builds inside the Furrow tree and on its own against an installed Furrow, with any
# instruction set: the package pins Eigen's alignments and allocator to the SDK's, so the
# program and the library agree on the layout of the Eigen objects they pass each other and on
# how their memory is freed.
#   cmake -S examples/qp_solve -B build -DCMAKE_PREFIX_PATH=<furrow prefix> \
#         -DCMAKE_CXX_FLAGS=-march=native
#   cmake --build build && build/furrow_qp_solve
cmake_minimum_required(VERSION 3.22)
project(furrow_qp_solve VERSION 1.0.0 LANGUAGES CXX)

if(NOT TARGET Furrow::ocp)
  find_package(furrow 0.1 REQUIRED)
  set(sdk_targets furrow::ocp furrow::runtime)
else()
  set(sdk_targets Furrow::ocp Furrow::runtime)
endif()

add_executable(furrow_qp_solve src/main.cpp)
target_link_libraries(furrow_qp_solve PRIVATE ${sdk_targets})
set_target_properties(furrow_qp_solve PROPERTIES
  CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
