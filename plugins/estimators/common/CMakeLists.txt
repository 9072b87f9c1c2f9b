# plugins/estimators/common: helpers shared by the estimator plugins (not a plugin): the
# chi-square innovation gate, the traction's excitation rule.
add_library(furrow_estimator_common STATIC src/chi_square_gate.cpp
  src/traction_excitation.cpp)
target_include_directories(furrow_estimator_common PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(furrow_estimator_common PUBLIC Furrow::runtime Furrow::model Boost::headers)
target_compile_features(furrow_estimator_common PUBLIC cxx_std_20)
