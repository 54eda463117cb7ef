# The Debian packages (`make package`, CPack), one per install component
# (cmake/monosl_install.cmake), in the build folder:
#   monosl_<version>_amd64.deb          the program, the libraries, the station's service
#   monosl-dev_<version>_amd64.deb      headers, the CMake package, monosl.pc
#   python3-monosl_<version>_amd64.deb  the Python package
# Packages install under /usr: the install scripts then put the configuration
# in /etc and the Python package where Debian's python3 finds it
# (cmake/monosl_install_dirs.cmake), so they are made with DESTDIR.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME monosl)
set(CPACK_PACKAGE_VENDOR "monosl")
set(MONOSL_PACKAGE_MAINTAINER "monosl maintainers <monosl@localhost>" CACHE STRING "Maintainer: of the Debian packages")
set(CPACK_PACKAGE_CONTACT "${MONOSL_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "3D measurement with one camera and a multi-line laser")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)

set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime development)
if(MONOSL_HAS_PYTHON)
  list(APPEND CPACK_COMPONENTS_ALL python)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)
# Depends: from the libraries the binaries link (dpkg-shlibdeps); monosl's own
# libraries are in the monosl package, which the others depend on.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
# dpkg-shlibdeps runs in each component's staging folder; the Python module's
# libraries are in the runtime component's, beside it.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ../runtime/usr/${CMAKE_INSTALL_LIBDIR})

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME monosl)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "systemd-sysusers | adduser")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SUGGESTS "postgresql, mosquitto")
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION
"3D measurement with one camera and a multi-line laser
 monosl measures gap and flush of car body panels, plane angle, distance and
 height maps of surfaces, the slip of a gripped object, and circular objects,
 with one camera and one multi-line laser: calibration, stripe extraction,
 triangulation and a virtual sensor with ground truth.
 .
 This package holds the monosl program, its shared libraries, and the
 measurement station (monosl serve) as the service monosl-serve.")
if(MONOSL_HAS_STATION)
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/packaging/debian/postinst
    ${PROJECT_SOURCE_DIR}/packaging/debian/prerm
    ${PROJECT_SOURCE_DIR}/packaging/debian/postrm
    ${PROJECT_SOURCE_DIR}/packaging/debian/conffiles)
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_STRICT_PERMISSION ON)
endif()

set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_NAME monosl-dev)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS
  "monosl (= ${PROJECT_VERSION}), libopencv-core-dev, libopencv-imgproc-dev, libopencv-imgcodecs-dev, \
libopencv-features2d-dev, libopencv-calib3d-dev, libopencv-video-dev, libopencv-videoio-dev, libeigen3-dev, libceres-dev, \
nlohmann-json3-dev, libyaml-cpp-dev, zlib1g-dev")
set(CPACK_DEBIAN_DEVELOPMENT_DESCRIPTION
"monosl: headers, CMake package and pkg-config file
 The public headers of the monosl libraries, find_package(monosl) with one
 component per library (monosl::gapflush, monosl::surface, ...), and monosl.pc.")

set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-monosl)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
# The extension is built for one Python version (_monosl.cpython-311-…).
math(EXPR next_minor "${Python3_VERSION_MINOR} + 1")
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS
  "monosl (= ${PROJECT_VERSION}), python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), \
python3 (<< ${Python3_VERSION_MAJOR}.${next_minor}), python3-numpy")
set(CPACK_DEBIAN_PYTHON_DESCRIPTION
"monosl for Python 3
 import monosl: the measurements of the monosl library on numpy images, with
 results as objects and the command line's JSON.")

include(CPack)
