# furrow_add_plugin(<name> SOURCES <src>... [LIBRARIES <lib>...] [OUTPUT_DIRECTORY <dir>] [NO_INSTALL])
#
# Builds a Furrow plugin: a shared library named libfurrow_<name>.so that exports one
# descriptor through FURROW_PLUGIN(...). The loader finds it by that file name, so <name>
# must equal the type name the plugin declares and the `type = "<name>"` a config uses.
#
# Works in the Furrow tree (links Furrow::runtime, outputs to the build's lib/furrow/plugins)
# and against an installed SDK after find_package(furrow) (links furrow::runtime, outputs to
# the current binary directory). Unless NO_INSTALL is given, `cmake --install` puts the plugin
# into ${FURROW_PLUGIN_INSTALL_DIR} (lib/furrow/plugins), where the furrow binary looks.
function(furrow_add_plugin name)
  cmake_parse_arguments(PLUGIN "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT PLUGIN_SOURCES)
    message(FATAL_ERROR "furrow_add_plugin(${name}): SOURCES is required")
  endif()
  set(target furrow_plugin_${name})
  add_library(${target} MODULE ${PLUGIN_SOURCES})
  if(TARGET Furrow::runtime)
    target_link_libraries(${target} PRIVATE Furrow::runtime ${PLUGIN_LIBRARIES})
  else()
    target_link_libraries(${target} PRIVATE furrow::runtime ${PLUGIN_LIBRARIES})
  endif()
  if(NOT PLUGIN_OUTPUT_DIRECTORY)
    if(DEFINED FURROW_PLUGIN_OUTPUT_DIR)
      set(PLUGIN_OUTPUT_DIRECTORY "${FURROW_PLUGIN_OUTPUT_DIR}")
    else()
      set(PLUGIN_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    endif()
  endif()
  # An installed plugin sits in <prefix>/lib/furrow/plugins and finds the runtime two levels
  # up; one built against an SDK in another prefix also finds it there.
  set(install_rpath "$ORIGIN/../..")
  if(DEFINED FURROW_LIBRARY_DIR)
    list(APPEND install_rpath "${FURROW_LIBRARY_DIR}")
  endif()
  # The ABI fingerprint includes __cplusplus, so plugins use the core's language level.
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME furrow_${name}
    PREFIX lib
    LIBRARY_OUTPUT_DIRECTORY "${PLUGIN_OUTPUT_DIRECTORY}"
    CXX_STANDARD 20
    CXX_STANDARD_REQUIRED ON
    CXX_EXTENSIONS OFF
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    INSTALL_RPATH "${install_rpath}")
  if(NOT PLUGIN_NO_INSTALL AND DEFINED FURROW_PLUGIN_INSTALL_DIR)
    install(TARGETS ${target} LIBRARY DESTINATION "${FURROW_PLUGIN_INSTALL_DIR}")
  endif()
endfunction()
