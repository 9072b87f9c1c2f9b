# core/model: the vehicle's vocabulary and the paper's adaptive kinematic model (header-only).
add_library(furrow_model INTERFACE)
add_library(Furrow::model ALIAS furrow_model)
target_include_directories(furrow_model INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(furrow_model INTERFACE Eigen3::Eigen)
target_compile_features(furrow_model INTERFACE cxx_std_20)
set_target_properties(furrow_model PROPERTIES EXPORT_NAME model)
