# What `cmake --install` (and the Debian packages, cmake/monosl_package.cmake)
# puts where, in three components:
#   runtime      the program, the shared libraries, the docs and man pages,
#                the station's systemd unit, its user and its example configuration
#   development  the public headers, the CMake package (find_package(monosl)),
#                monosl.pc, the libraries' link names (and the static libraries)
#   python       the Python package
# The libraries are monosl_<module> of cmake/monosl.cmake: a module that
# names public HEADERS is installed and exported as monosl::<module>; one
# without (station, testing) is a static part of the program and the tests.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The ABI may change with every 0.x release, so the SONAME carries the minor
# version until 1.0 (libmonosl_core.so.0.2), then the major version only.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(MONOSL_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  set(MONOSL_VERSION_COMPATIBILITY SameMinorVersion)
else()
  set(MONOSL_SOVERSION ${PROJECT_VERSION_MAJOR})
  set(MONOSL_VERSION_COMPATIBILITY SameMajorVersion)
endif()

set(MONOSL_CMAKE_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/monosl)
# The installed program and Python module find the libraries relative to
# themselves, wherever the prefix is.
file(RELATIVE_PATH MONOSL_BIN_TO_LIB /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
set(MONOSL_PROGRAM_RPATH "$ORIGIN/${MONOSL_BIN_TO_LIB}")
# <prefix>/lib/python3…/dist-packages/monosl → <prefix>
set(MONOSL_PYTHON_MODULE_RPATH "$ORIGIN/../../../../${CMAKE_INSTALL_LIBDIR}")

# monosl_install_library(<target> <module> <headers…>): installs and exports
# the library as monosl::<module>, with its public headers under
# include/monosl/<module>/.
function(monosl_install_library target module)
  set_target_properties(${target} PROPERTIES
    EXPORT_NAME ${module}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${MONOSL_SOVERSION}
    INSTALL_RPATH "$ORIGIN"
    # No -Dmonosl_<module>_EXPORTS: the shared and the static libraries then
    # compile with the same flags, and share ccache's objects.
    DEFINE_SYMBOL "")
  target_compile_features(${target} PUBLIC cxx_std_20)
  install(TARGETS ${target} EXPORT monoslTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT development
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
  set(headers "")
  foreach(header IN LISTS ARGN)
    if(NOT IS_ABSOLUTE ${header})
      set(header ${CMAKE_CURRENT_SOURCE_DIR}/${header})
    endif()
    list(APPEND headers ${header})
    get_filename_component(name ${header} NAME)
    set_property(GLOBAL APPEND PROPERTY MONOSL_PUBLIC_HEADERS "monosl/${module}/${name}=${header}")
  endforeach()
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/monosl/${module} COMPONENT development)
  set_property(GLOBAL APPEND PROPERTY MONOSL_INSTALLED_MODULES ${module})
endfunction()

# A public header may include only public headers: each `#include
# "monosl/…"` of one must name another, or the installed headers would not
# compile. Checked at configuration, naming the header and what it includes.
function(monosl_check_public_headers)
  get_property(entries GLOBAL PROPERTY MONOSL_PUBLIC_HEADERS)
  set(public "")
  foreach(entry IN LISTS entries)
    string(REGEX REPLACE "=.*" "" name "${entry}")
    list(APPEND public ${name})
  endforeach()
  foreach(entry IN LISTS entries)
    string(REGEX REPLACE "=.*" "" name "${entry}")
    string(REGEX REPLACE "^[^=]*=" "" file "${entry}")
    file(STRINGS ${file} includes REGEX "^#include \"monosl/")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" included "${line}")
      if(NOT included IN_LIST public)
        message(FATAL_ERROR "${name} is a public header but includes ${included}, which is not: "
                            "list it among its module's HEADERS, or keep it out of ${name}")
      endif()
    endforeach()
  endforeach()
endfunction()

# The program, the CMake package, monosl.pc, the docs and man pages, the
# station's service; called once every target exists.
function(monosl_install_project)
  monosl_check_public_headers()
  get_property(modules GLOBAL PROPERTY MONOSL_INSTALLED_MODULES)

  set_target_properties(monosl PROPERTIES INSTALL_RPATH "${MONOSL_PROGRAM_RPATH}")
  install(TARGETS monosl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

  # The CMake package: monosl::<module> for every installed module, and its
  # components by the same names.
  install(EXPORT monoslTargets NAMESPACE monosl:: DESTINATION ${MONOSL_CMAKE_PACKAGE_DIR} COMPONENT development)
  string(REPLACE ";" ", " MONOSL_MODULE_LIST "${modules}")
  if(BUILD_SHARED_LIBS)
    set(MONOSL_STATIC_LIBRARIES FALSE)
  else()
    set(MONOSL_STATIC_LIBRARIES TRUE)
  endif()
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/monoslConfig.cmake.in
    ${CMAKE_BINARY_DIR}/package/monoslConfig.cmake INSTALL_DESTINATION ${MONOSL_CMAKE_PACKAGE_DIR})
  write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/monoslConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY ${MONOSL_VERSION_COMPATIBILITY})
  install(FILES ${CMAKE_BINARY_DIR}/package/monoslConfig.cmake ${CMAKE_BINARY_DIR}/package/monoslConfigVersion.cmake
                ${PROJECT_SOURCE_DIR}/cmake/FindOpenCVModules.cmake
          DESTINATION ${MONOSL_CMAKE_PACKAGE_DIR} COMPONENT development)

  # monosl.pc: every library, the first one (io) on top of the others.
  set(libs "")
  foreach(module IN LISTS modules)
    list(PREPEND libs "-lmonosl_${module}")
  endforeach()
  string(REPLACE ";" " " MONOSL_PC_LIBS "${libs}")
  set(MONOSL_PC_OPENCV_LIBS "")
  foreach(module IN ITEMS calib3d features2d videoio imgcodecs imgproc core)
    string(APPEND MONOSL_PC_OPENCV_LIBS " -lopencv_${module}")
  endforeach()
  set(MONOSL_PC_PRIVATE "-lceres -lz")
  if(MONOSL_HAS_ARAVIS)
    string(APPEND MONOSL_PC_PRIVATE " ${ARAVIS_LDFLAGS}")
  endif()
  if(MONOSL_HAS_MQTT)
    string(APPEND MONOSL_PC_PRIVATE " ${MOSQUITTO_LDFLAGS}")
  endif()
  string(REPLACE ";" " " MONOSL_PC_PRIVATE "${MONOSL_PC_PRIVATE}")
  if(NOT BUILD_SHARED_LIBS)
    # Static libraries bring none of their own: every program links them.
    string(APPEND MONOSL_PC_OPENCV_LIBS " ${MONOSL_PC_PRIVATE}")
  endif()
  file(RELATIVE_PATH MONOSL_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
  string(REGEX REPLACE "/$" "" MONOSL_PC_TO_PREFIX "${MONOSL_PC_TO_PREFIX}")
  configure_file(${PROJECT_SOURCE_DIR}/cmake/monosl.pc.in ${CMAKE_BINARY_DIR}/package/monosl.pc @ONLY)
  install(FILES ${CMAKE_BINARY_DIR}/package/monosl.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT development)

  # The docs, and the man pages compressed as Debian wants them.
  file(GLOB docs ${PROJECT_SOURCE_DIR}/docs/*.md)
  install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md ${docs}
          DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
  file(GLOB man_pages ${PROJECT_SOURCE_DIR}/docs/man/*.1)
  set(compressed "")
  foreach(page IN LISTS man_pages)
    get_filename_component(name ${page} NAME)
    set(gz ${CMAKE_BINARY_DIR}/man/${name}.gz)
    add_custom_command(OUTPUT ${gz}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man
      COMMAND gzip -9n -c ${page} > ${gz}
      DEPENDS ${page} VERBATIM)
    list(APPEND compressed ${gz})
  endforeach()
  add_custom_target(monosl_man_pages ALL DEPENDS ${compressed})
  install(FILES ${compressed} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT runtime)

  if(MONOSL_HAS_STATION)
    monosl_install_station_service()
  endif()
endfunction()

# The station as a service: monosl-serve.service runs `monosl serve` on
# <sysconfdir>/monosl/station.yaml as the system user monosl (made from
# sysusers.d), its data in /var/lib/monosl (the unit's StateDirectory). The
# configuration's folder is decided when installing: /etc for the prefix
# /usr (the Debian package), <prefix>/etc otherwise, as GNUInstallDirs does.
function(monosl_install_station_service)
  set(packaging ${PROJECT_SOURCE_DIR}/packaging)
  install(FILES ${packaging}/monosl.sysusers.conf DESTINATION lib/sysusers.d
          RENAME monosl.conf COMPONENT runtime)
  install(CODE "
    include(\"${PROJECT_SOURCE_DIR}/cmake/monosl_install_dirs.cmake\")
    set(MONOSL_INSTALL_BINDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
    configure_file(\"${packaging}/monosl-serve.service.in\" \"${CMAKE_BINARY_DIR}/package/monosl-serve.service\" @ONLY)
    file(INSTALL \"${CMAKE_BINARY_DIR}/package/monosl-serve.service\"
         DESTINATION \"\${CMAKE_INSTALL_PREFIX}/lib/systemd/system\")
    file(INSTALL \"${packaging}/station.yaml\" DESTINATION \"\${MONOSL_INSTALL_SYSCONFDIR}/monosl\")"
    COMPONENT runtime)
endfunction()
