# plugins/controllers/lmpc: the paper's ISL-LMPC (Sec. IV) over core/ocp's QP solvers, as the "lmpc" controller plugin.
file(GLOB FURROW_LMPC_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
list(REMOVE_ITEM FURROW_LMPC_CORE_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/src/lmpc_plugin.cpp")

# Transforms, linear model, QP and controller classes, linked by the plugin, its tests and bench.
add_library(furrow_lmpc_core STATIC ${FURROW_LMPC_CORE_SOURCES})
target_include_directories(furrow_lmpc_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(furrow_lmpc_core PUBLIC Furrow::runtime Furrow::ocp Furrow::model
  Eigen3::Eigen Boost::headers)
target_compile_features(furrow_lmpc_core PUBLIC cxx_std_20)

furrow_add_plugin(lmpc SOURCES src/lmpc_plugin.cpp LIBRARIES furrow_lmpc_core)
