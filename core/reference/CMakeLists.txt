# core/reference: time-based reference trajectories (figure-8, CSV) with segment labels.
file(GLOB FURROW_REFERENCE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(furrow_reference SHARED ${FURROW_REFERENCE_SOURCES})
add_library(Furrow::reference ALIAS furrow_reference)
target_include_directories(furrow_reference PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(furrow_reference PUBLIC Furrow::model PRIVATE Furrow::text)
set_target_properties(furrow_reference PROPERTIES
  EXPORT_NAME reference OUTPUT_NAME furrow_reference VERSION ${PROJECT_VERSION} SOVERSION 0)
