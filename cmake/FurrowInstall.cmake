# Installs the binary, plugins, public headers and the CMake package `furrow` (the SDK).
#
# Layout under the prefix:
#   bin/furrow
#   lib/libfurrow_{runtime,reference,ocp,text}.so*    lib/furrow/plugins/libfurrow_<type>.so
#   include/furrow/{runtime,model,reference,ocp,text}/*.hpp
#   lib/cmake/furrow/{furrowConfig,furrowConfigVersion,furrowTargets*,FurrowPlugin}.cmake
#   share/furrow/{docs,configs}/
include(CMakePackageConfigHelpers)

set(FURROW_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/furrow")
set(FURROW_SDK_TARGETS furrow_model furrow_text furrow_reference furrow_runtime furrow_ocp)

# Installed libraries find each other next to themselves; the binary finds them in ../lib
# (set where the binary is defined). Plugins get $ORIGIN/../.. from furrow_add_plugin.
foreach(target IN LISTS FURROW_SDK_TARGETS)
  get_target_property(type ${target} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    set_target_properties(${target} PROPERTIES INSTALL_RPATH "$ORIGIN")
  endif()
endforeach()

# The installed targets carry Eigen's layout as this build has it (FurrowEigenLayout.cmake,
# included at the top).
target_compile_definitions(furrow_model INTERFACE
  "$<INSTALL_INTERFACE:EIGEN_MAX_ALIGN_BYTES=${FURROW_EIGEN_MAX_ALIGN_BYTES}>"
  "$<INSTALL_INTERFACE:EIGEN_MAX_STATIC_ALIGN_BYTES=${FURROW_EIGEN_MAX_STATIC_ALIGN_BYTES}>"
  "$<INSTALL_INTERFACE:EIGEN_MALLOC_ALREADY_ALIGNED=${FURROW_EIGEN_MALLOC_ALREADY_ALIGNED}>")

install(TARGETS ${FURROW_SDK_TARGETS}
  EXPORT furrowTargets
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}"
  INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(TARGETS furrow RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")

file(GLOB FURROW_PUBLIC_INCLUDE_DIRS LIST_DIRECTORIES true "${PROJECT_SOURCE_DIR}/core/*/include")
foreach(dir IN LISTS FURROW_PUBLIC_INCLUDE_DIRS)
  install(DIRECTORY "${dir}/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
    FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
endforeach()

install(EXPORT furrowTargets
  NAMESPACE furrow::
  FILE furrowTargets.cmake
  DESTINATION "${FURROW_CMAKE_INSTALL_DIR}")

configure_package_config_file(
  "${PROJECT_SOURCE_DIR}/cmake/furrowConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/cmake/furrowConfig.cmake"
  INSTALL_DESTINATION "${FURROW_CMAKE_INSTALL_DIR}"
  PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_BINDIR FURROW_PLUGIN_INSTALL_DIR)
write_basic_package_version_file(
  "${PROJECT_BINARY_DIR}/cmake/furrowConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}"
  COMPATIBILITY SameMajorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/cmake/furrowConfig.cmake"
  "${PROJECT_BINARY_DIR}/cmake/furrowConfigVersion.cmake"
  "${PROJECT_SOURCE_DIR}/cmake/FurrowPlugin.cmake"
  DESTINATION "${FURROW_CMAKE_INSTALL_DIR}")

# Documentation and ready-to-run configs; OPTIONAL because either may not exist yet.
install(DIRECTORY "${PROJECT_SOURCE_DIR}/docs/" DESTINATION "${CMAKE_INSTALL_DATADIR}/furrow/docs"
  OPTIONAL)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/configs/"
  DESTINATION "${CMAKE_INSTALL_DATADIR}/furrow/configs" OPTIONAL)
