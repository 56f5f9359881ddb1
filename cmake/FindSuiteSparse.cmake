# FindSuiteSparse: Debian's SuiteSparse 5.12 ships neither CMake configs nor pkg-config files.
# Finds the headers and the libraries mmrl uses and makes imported targets named as SuiteSparse 7
# names them, so a later SuiteSparse with its own configs drops in unchanged:
#   SuiteSparse::SuiteSparseConfig  SuiteSparse::CHOLMOD  SuiteSparse::UMFPACK
include(FindPackageHandleStandardArgs)

find_path(SuiteSparse_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(SuiteSparse_CONFIG_LIBRARY suitesparseconfig)
find_library(SuiteSparse_CHOLMOD_LIBRARY cholmod)
find_library(SuiteSparse_UMFPACK_LIBRARY umfpack)

find_package_handle_standard_args(SuiteSparse
  REQUIRED_VARS SuiteSparse_INCLUDE_DIR SuiteSparse_CONFIG_LIBRARY SuiteSparse_CHOLMOD_LIBRARY
                SuiteSparse_UMFPACK_LIBRARY)

if(SuiteSparse_FOUND AND NOT TARGET SuiteSparse::CHOLMOD)
  add_library(SuiteSparse::SuiteSparseConfig UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::SuiteSparseConfig PROPERTIES
    IMPORTED_LOCATION "${SuiteSparse_CONFIG_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}")
  add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
    IMPORTED_LOCATION "${SuiteSparse_CHOLMOD_LIBRARY}"
    INTERFACE_LINK_LIBRARIES SuiteSparse::SuiteSparseConfig)
  add_library(SuiteSparse::UMFPACK UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::UMFPACK PROPERTIES
    IMPORTED_LOCATION "${SuiteSparse_UMFPACK_LIBRARY}"
    INTERFACE_LINK_LIBRARIES SuiteSparse::SuiteSparseConfig)
endif()
mark_as_advanced(SuiteSparse_INCLUDE_DIR SuiteSparse_CONFIG_LIBRARY SuiteSparse_CHOLMOD_LIBRARY
                 SuiteSparse_UMFPACK_LIBRARY)
