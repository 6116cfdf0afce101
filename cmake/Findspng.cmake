# Findspng.cmake: finds libspng (Debian's libspng-dev ships a pkg-config file but no CMake
# package) and defines the imported target spng::spng. Used by the build and installed beside
# tautConfig.cmake, which finds it through find_dependency(spng).
#
# Sets spng_FOUND, spng_VERSION (from pkg-config, when known), spng_INCLUDE_DIR, spng_LIBRARY.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(PC_spng QUIET spng)
endif()
find_path(spng_INCLUDE_DIR spng.h HINTS ${PC_spng_INCLUDE_DIRS})
find_library(spng_LIBRARY NAMES spng HINTS ${PC_spng_LIBRARY_DIRS})
if(PC_spng_VERSION)
  set(spng_VERSION ${PC_spng_VERSION})
endif()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(spng REQUIRED_VARS spng_LIBRARY spng_INCLUDE_DIR
                                  VERSION_VAR spng_VERSION)
if(spng_FOUND AND NOT TARGET spng::spng)
  add_library(spng::spng UNKNOWN IMPORTED)
  set_target_properties(spng::spng PROPERTIES
    IMPORTED_LOCATION "${spng_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${spng_INCLUDE_DIR}")
endif()
mark_as_advanced(spng_INCLUDE_DIR spng_LIBRARY)
