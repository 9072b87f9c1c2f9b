# plugins/estimators/nmhe: the paper's NMHE (Sec. III-A) on the core/ocp engine as the "nmhe" estimator plugin.
file(GLOB FURROW_NMHE_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
list(REMOVE_ITEM FURROW_NMHE_CORE_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/src/nmhe_plugin.cpp")

# The estimator and the plugin class, linked by the plugin module, its tests and its benchmark.
add_library(furrow_nmhe_core STATIC ${FURROW_NMHE_CORE_SOURCES})
target_include_directories(furrow_nmhe_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(furrow_nmhe_core PUBLIC furrow_estimator_common Furrow::runtime Furrow::model Furrow::ocp
  Eigen3::Eigen Boost::headers)
target_compile_features(furrow_nmhe_core PUBLIC cxx_std_20)

furrow_add_plugin(nmhe SOURCES src/nmhe_plugin.cpp LIBRARIES furrow_nmhe_core)
