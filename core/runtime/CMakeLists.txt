# core/runtime: plugin ABI and loader, strict config, scheduler, logging, metrics and the CLI.
file(GLOB FURROW_RUNTIME_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(furrow_runtime SHARED ${FURROW_RUNTIME_SOURCES})
add_library(Furrow::runtime ALIAS furrow_runtime)
target_include_directories(furrow_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(furrow_runtime
  PUBLIC Furrow::model Furrow::reference Boost::headers
  PRIVATE Furrow::text Boost::filesystem tomlplusplus::tomlplusplus Threads::Threads
          ${CMAKE_DL_LIBS})
target_compile_definitions(furrow_runtime PRIVATE
  FURROW_VERSION="${PROJECT_VERSION}"
  FURROW_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${FURROW_PLUGIN_INSTALL_DIR}"
  FURROW_INSTALL_PLOT_DIR="${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/furrow/plot")
set_target_properties(furrow_runtime PROPERTIES
  EXPORT_NAME runtime OUTPUT_NAME furrow_runtime VERSION ${PROJECT_VERSION} SOVERSION 0)

# The `furrow` binary: a thin main over the runtime's CLI.
add_executable(furrow cli/main.cpp)
target_link_libraries(furrow PRIVATE furrow_runtime)
set_target_properties(furrow PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# The scripts behind `furrow compare` and `furrow plot`: copied next to the build's binary
# (build/<preset>/share/furrow/plot) and installed with the SDK, where the binary finds them.
file(GLOB FURROW_PLOT_SCRIPTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/plot/*.py")
foreach(script IN LISTS FURROW_PLOT_SCRIPTS)
  get_filename_component(script_name "${script}" NAME)
  configure_file("${script}" "${CMAKE_BINARY_DIR}/share/furrow/plot/${script_name}" COPYONLY)
endforeach()
install(FILES ${FURROW_PLOT_SCRIPTS} DESTINATION "${CMAKE_INSTALL_DATADIR}/furrow/plot")
