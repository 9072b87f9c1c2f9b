# core/ocp: integrators with AutoDiff sensitivities, multiple-shooting OCP, QP solvers, Ipopt.
file(GLOB FURROW_OCP_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(furrow_ocp SHARED ${FURROW_OCP_SOURCES})
add_library(Furrow::ocp ALIAS furrow_ocp)
target_include_directories(furrow_ocp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(furrow_ocp PUBLIC Furrow::model Eigen3::Eigen
  PRIVATE Furrow::cholmod PkgConfig::IPOPT)
set_target_properties(furrow_ocp PROPERTIES
  EXPORT_NAME ocp OUTPUT_NAME furrow_ocp VERSION ${PROJECT_VERSION} SOVERSION 0)
