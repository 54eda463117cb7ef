# The optional parts of monosl and what each needs:
#   MONOSL_WITH_STATION   `monosl serve`               cpp-httplib, SQLite, OpenSSL's libcrypto
#   MONOSL_WITH_ARAVIS    live cameras (aravis:…)      Aravis 0.8
#   MONOSL_WITH_POSTGRES  the station's PostgreSQL store  libpqxx (and the station)
#   MONOSL_WITH_MQTT      results to an MQTT broker    libmosquitto
#   MONOSL_WITH_PYTHON    the Python package           Python 3 (development files), pybind11
# Each is AUTO (the default: built where its dependencies are found), ON (the
# configuration fails when one is missing) or OFF. The outcome is
# MONOSL_HAS_<PART> (TRUE or FALSE), MONOSL_WHY_NOT_<PART> (the reason it is
# not built, for the summary and for the commands that need it), and the
# imported targets PkgConfig::ARAVIS, PkgConfig::MOSQUITTO, PkgConfig::PQXX,
# PkgConfig::HTTPLIB, PkgConfig::SQLITE, PkgConfig::OPENSSL and pybind11's.

set(MONOSL_PART_NAMES STATION ARAVIS POSTGRES MQTT PYTHON)
set(MONOSL_PART_TITLE_STATION "the station")
set(MONOSL_PART_TITLE_ARAVIS "Aravis cameras")
set(MONOSL_PART_TITLE_POSTGRES "PostgreSQL")
set(MONOSL_PART_TITLE_MQTT "MQTT")
set(MONOSL_PART_TITLE_PYTHON "Python")

# The option's value as AUTO, ON or OFF, whatever spelling of a boolean was given.
function(monosl_part_request part out)
  set(value "${MONOSL_WITH_${part}}")
  string(TOUPPER "${value}" upper)
  if(upper STREQUAL "AUTO" OR upper STREQUAL "")
    set(${out} AUTO PARENT_SCOPE)
  elseif(value)
    set(${out} ON PARENT_SCOPE)
  else()
    set(${out} OFF PARENT_SCOPE)
  endif()
endfunction()

# Decides one part: `missing` lists the Debian packages not found (empty: all found).
function(monosl_decide_part part missing)
  monosl_part_request(${part} request)
  if(request STREQUAL "OFF")
    set(has FALSE)
    set(why "MONOSL_WITH_${part}=OFF")
  elseif(missing)
    string(REPLACE ";" ", " missing_text "${missing}")
    if(request STREQUAL "ON")
      message(FATAL_ERROR "MONOSL_WITH_${part}=ON, but ${MONOSL_PART_TITLE_${part}} needs ${missing_text}, which "
                          "was not found: install it (scripts/install-deps does), or configure with -DMONOSL_WITH_${part}=OFF")
    endif()
    set(has FALSE)
    set(why "MONOSL_WITH_${part}=AUTO, and ${missing_text} was not found")
  else()
    set(has TRUE)
    set(why "")
  endif()
  set(MONOSL_HAS_${part} ${has} PARENT_SCOPE)
  set(MONOSL_WHY_NOT_${part} "${why}" PARENT_SCOPE)
endfunction()

foreach(part IN LISTS MONOSL_PART_NAMES)
  set(MONOSL_WITH_${part} AUTO CACHE STRING "Build ${MONOSL_PART_TITLE_${part}}: AUTO (where its dependencies are found), ON or OFF")
  set_property(CACHE MONOSL_WITH_${part} PROPERTY STRINGS AUTO ON OFF)
endforeach()
# MONOSL_PYTHON=OFF, the option's older name, still leaves Python out.
if(DEFINED MONOSL_PYTHON AND NOT MONOSL_PYTHON)
  set(MONOSL_WITH_PYTHON OFF)
endif()

# pkg_check_modules for a part that is not OFF; appends `package` to `missing_var` when not found.
macro(monosl_find_pkg part prefix module package missing_var)
  monosl_part_request(${part} _request)
  if(NOT _request STREQUAL "OFF")
    find_package(PkgConfig QUIET)
    if(PKG_CONFIG_FOUND)
      pkg_check_modules(${prefix} QUIET IMPORTED_TARGET ${module})
    endif()
    if(NOT ${prefix}_FOUND)
      list(APPEND ${missing_var} ${package})
    endif()
  endif()
endmacro()

set(missing "")
monosl_find_pkg(STATION HTTPLIB cpp-httplib libcpp-httplib-dev missing)
monosl_find_pkg(STATION SQLITE sqlite3 libsqlite3-dev missing)
monosl_find_pkg(STATION OPENSSL libcrypto libssl-dev missing)
monosl_decide_part(STATION "${missing}")

set(missing "")
monosl_find_pkg(ARAVIS ARAVIS aravis-0.8 libaravis-dev missing)
monosl_decide_part(ARAVIS "${missing}")

set(missing "")
monosl_find_pkg(MQTT MOSQUITTO libmosquitto libmosquitto-dev missing)
monosl_decide_part(MQTT "${missing}")

# The PostgreSQL store is a part of the station.
set(missing "")
monosl_part_request(POSTGRES request)
if(NOT MONOSL_HAS_STATION AND NOT request STREQUAL "OFF")
  if(request STREQUAL "ON")
    message(FATAL_ERROR "MONOSL_WITH_POSTGRES=ON needs the station, which is not built (${MONOSL_WHY_NOT_STATION})")
  endif()
  set(MONOSL_HAS_POSTGRES FALSE)
  set(MONOSL_WHY_NOT_POSTGRES "the station is not built")
else()
  monosl_find_pkg(POSTGRES PQXX libpqxx libpqxx-dev missing)
  monosl_decide_part(POSTGRES "${missing}")
endif()

# Debian's python3, whose numpy, pytest and pybind11 scripts/install-deps installs
# (not another python3 that happens to come first on the PATH).
set(missing "")
monosl_part_request(PYTHON request)
if(NOT request STREQUAL "OFF")
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(NOT Python3_Development.Module_FOUND)
    list(APPEND missing python3-dev)
  endif()
  find_package(pybind11 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    list(APPEND missing pybind11-dev)
  endif()
endif()
monosl_decide_part(PYTHON "${missing}")

# What is built and what is not, and why; MONOSL_PARTS_SUMMARY for the
# summary printed at the end of the configuration.
set(MONOSL_PARTS_SUMMARY "")
foreach(part IN LISTS MONOSL_PART_NAMES)
  if(MONOSL_HAS_${part})
    string(APPEND MONOSL_PARTS_SUMMARY "  + ${MONOSL_PART_TITLE_${part}}\n")
  else()
    string(APPEND MONOSL_PARTS_SUMMARY "  - ${MONOSL_PART_TITLE_${part}}: not built (${MONOSL_WHY_NOT_${part}})\n")
  endif()
endforeach()

# The values for src/monosl/core/build_parts.h.in: 1/0 and the reasons.
foreach(part IN LISTS MONOSL_PART_NAMES)
  if(MONOSL_HAS_${part})
    set(MONOSL_BUILT_${part} 1)
  else()
    set(MONOSL_BUILT_${part} 0)
  endif()
endforeach()
