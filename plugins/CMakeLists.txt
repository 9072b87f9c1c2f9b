# plugins: estimators and controllers, each one shared library loaded by the core.
file(GLOB FURROW_PLUGIN_DIRS LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*/*")
foreach(dir IN LISTS FURROW_PLUGIN_DIRS)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()
