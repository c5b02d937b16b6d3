# Finds SUMO's C++ client libraries (Debian package `sumo`, 1.15 or later):
#   SUMO::libsumo   libsumocpp.so  — SUMO embedded in the process
#   SUMO::libtraci  libtracicpp.so — TraCI client to a SUMO server
# and sets SUMOLibs_FOUND, SUMO_INCLUDE_DIR, SUMO_BINARY (the `sumo` program, used by tests
# that start a server) and SUMO_HOME_DEFAULT (SUMO's data directory, for SUMO_HOME).
# Hints: the SUMO_HOME environment variable or -DSUMO_ROOT=<prefix>.

set(_sumo_hints ${SUMO_ROOT} $ENV{SUMO_HOME})
find_path(SUMO_INCLUDE_DIR NAMES libsumo/libsumo.h libsumo/libtraci.h
  HINTS ${_sumo_hints} PATH_SUFFIXES include)
find_library(SUMO_LIBSUMO_LIBRARY NAMES sumocpp libsumocpp HINTS ${_sumo_hints} PATH_SUFFIXES lib bin)
find_library(SUMO_LIBTRACI_LIBRARY NAMES tracicpp libtracicpp HINTS ${_sumo_hints} PATH_SUFFIXES lib bin)
find_program(SUMO_BINARY NAMES sumo HINTS ${_sumo_hints} PATH_SUFFIXES bin)
find_path(SUMO_HOME_DEFAULT NAMES data/xsd/net_file.xsd
  HINTS ${_sumo_hints} PATHS /usr/share/sumo /usr/local/share/sumo)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SUMOLibs
  REQUIRED_VARS SUMO_INCLUDE_DIR SUMO_LIBSUMO_LIBRARY SUMO_LIBTRACI_LIBRARY
  REASON_FAILURE_MESSAGE
    "the SUMO bridge needs SUMO's C++ libraries libsumocpp and libtracicpp with their headers \
libsumo/libsumo.h and libsumo/libtraci.h. On Debian 12: `apt-get install sumo sumo-tools` \
(scripts/setup.sh does it). Elsewhere set SUMO_HOME or -DSUMO_ROOT=<prefix>, or configure \
with -DV2VLP_WITH_SUMO=OFF to build without the bridge.")

if(SUMOLibs_FOUND)
  foreach(_lib libsumo libtraci)
    string(TOUPPER ${_lib} _LIB)
    if(NOT TARGET SUMO::${_lib})
      add_library(SUMO::${_lib} UNKNOWN IMPORTED)
      set_target_properties(SUMO::${_lib} PROPERTIES
        IMPORTED_LOCATION "${SUMO_${_LIB}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${SUMO_INCLUDE_DIR}")
    endif()
  endforeach()
endif()
mark_as_advanced(SUMO_INCLUDE_DIR SUMO_LIBSUMO_LIBRARY SUMO_LIBTRACI_LIBRARY SUMO_BINARY SUMO_HOME_DEFAULT)
