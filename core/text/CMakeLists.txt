# core/text: the text every floor writes: numbers (shortest, or as TOML floats) and quoted
# strings, escaped by the format they go into (TOML, JSON, a CSV field, a message).
file(GLOB FURROW_TEXT_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(furrow_text SHARED ${FURROW_TEXT_SOURCES})
add_library(Furrow::text ALIAS furrow_text)
target_include_directories(furrow_text PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(furrow_text PUBLIC cxx_std_20)
set_target_properties(furrow_text PROPERTIES
  EXPORT_NAME text OUTPUT_NAME furrow_text VERSION ${PROJECT_VERSION} SOVERSION 0)
