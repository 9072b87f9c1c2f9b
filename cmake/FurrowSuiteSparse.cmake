# Finds CHOLMOD (SuiteSparse) from Debian's libsuitesparse-dev and defines Furrow::cholmod.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
foreach(component amd camd colamd ccolamd)
  find_library(SUITESPARSE_${component}_LIBRARY ${component} REQUIRED)
  list(APPEND SUITESPARSE_ORDERING_LIBRARIES ${SUITESPARSE_${component}_LIBRARY})
endforeach()
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)
if(NOT TARGET Furrow::cholmod)
  add_library(Furrow::cholmod INTERFACE IMPORTED)
  set_target_properties(Furrow::cholmod PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES
      "${CHOLMOD_LIBRARY};${SUITESPARSE_ORDERING_LIBRARIES};${SUITESPARSE_CONFIG_LIBRARY};${LAPACK_LIBRARIES};${BLAS_LIBRARIES}")
endif()
