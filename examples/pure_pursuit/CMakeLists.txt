# examples/pure_pursuit: an out-of-tree controller plugin built against the Furrow SDK.
#
# Builds inside the Furrow tree (the top-level CMakeLists adds this directory) and on its own
# against an installed Furrow:
#   cmake -S examples/pure_pursuit -B build -DCMAKE_PREFIX_PATH=<furrow prefix>
#   cmake --build build
#   FURROW_PLUGIN_PATH=$PWD/build furrow describe pure_pursuit
cmake_minimum_required(VERSION 3.22)
project(furrow_pure_pursuit VERSION 1.0.0 LANGUAGES CXX)

# In the Furrow tree the core targets already exist; elsewhere the SDK provides them together
# with furrow_add_plugin().
if(NOT TARGET Furrow::runtime)
  find_package(furrow 0.1 REQUIRED)
endif()

# Produces libfurrow_pure_pursuit.so: the file name the loader derives from
# `type = "pure_pursuit"`. The runtime brings the model and reference headers with it.
furrow_add_plugin(pure_pursuit
  SOURCES
    src/plugin.cpp
    src/pure_pursuit_controller.cpp
    src/reference_path.cpp)
