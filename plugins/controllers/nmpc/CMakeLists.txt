# plugins/controllers/nmpc: the paper's NMPC (eq. 9) over core/ocp's RTI, as the "nmpc" controller plugin.
file(GLOB FURROW_NMPC_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
list(REMOVE_ITEM FURROW_NMPC_CORE_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/src/nmpc_plugin.cpp")

# The problem, settings and controller classes, linked by the plugin module, its tests and bench.
add_library(furrow_nmpc_core STATIC ${FURROW_NMPC_CORE_SOURCES})
target_include_directories(furrow_nmpc_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(furrow_nmpc_core PUBLIC Furrow::runtime Furrow::ocp Furrow::model
  Eigen3::Eigen Boost::headers)
target_compile_features(furrow_nmpc_core PUBLIC cxx_std_20)

furrow_add_plugin(nmpc SOURCES src/nmpc_plugin.cpp LIBRARIES furrow_nmpc_core)
