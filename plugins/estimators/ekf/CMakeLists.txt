# plugins/estimators/ekf: the ISL-LMPC extended Kalman filter (paper Sec. IV-A) as the "ekf" estimator plugin.
file(GLOB FURROW_EKF_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
list(REMOVE_ITEM FURROW_EKF_CORE_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/src/ekf_plugin.cpp")

# The filter and the estimator class, linked by the plugin module, its tests and its benchmark.
add_library(furrow_ekf_core STATIC ${FURROW_EKF_CORE_SOURCES})
target_include_directories(furrow_ekf_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(furrow_ekf_core PUBLIC furrow_estimator_common Furrow::runtime Furrow::model Furrow::ocp
  Eigen3::Eigen Boost::headers)
target_compile_features(furrow_ekf_core PUBLIC cxx_std_20)

furrow_add_plugin(ekf SOURCES src/ekf_plugin.cpp LIBRARIES furrow_ekf_core)
