cmake_minimum_required(VERSION 3.22)
project(monosl VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries are linked into the Python extension as well as the programs.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MONOSL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MONOSL_BENCH "Build the benchmarks in bench/" ON)
option(MONOSL_TESTS "Build the unit tests" ON)
option(BUILD_SHARED_LIBS "Build the monosl libraries as shared libraries (OFF: static)" ON)
option(MONOSL_FUZZ "Build the libFuzzer targets in fuzz/ (clang; everything with ASan and UBSan)" OFF)

# Objects already compiled with the same flags (another build folder, a rebuild after a clean) come from ccache.
# Its base folder, the source tree, makes the paths in the compile commands relative, so that the build
# folders (build/, build-minimal/, pip's build-pip/) share their objects.
# The sanitized build's objects carry line tables, which name the folder compiled in: the source tree's
# path is mapped out of them, and ccache leaves the folder and the fuzzers' ignorelist path out of its
# hash (the list's content is hashed through MONOSL_COVERAGE_IGNORELIST_SHA1), so that a clone in
# another folder shares them too.
find_program(MONOSL_CCACHE ccache)
if(MONOSL_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(ccache_settings CCACHE_BASEDIR=${PROJECT_SOURCE_DIR})
  if(MONOSL_SANITIZE OR MONOSL_FUZZ)
    list(APPEND ccache_settings CCACHE_NOHASHDIR=1 "CCACHE_IGNOREOPTIONS=-fsanitize-coverage-ignorelist=*")
  endif()
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env ${ccache_settings} ${MONOSL_CCACHE})
endif()

add_compile_options(-Wall -Wextra)
if(MONOSL_SANITIZE OR MONOSL_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      -ffile-prefix-map=${PROJECT_SOURCE_DIR}/=)
  add_link_options(-fsanitize=address,undefined)
endif()
# Time limits of the tests: under the sanitizers the same tests run several times slower.
if(MONOSL_SANITIZE)
  set(MONOSL_TEST_TIME_SCALE 4)
else()
  set(MONOSL_TEST_TIME_SCALE 1)
endif()
if(MONOSL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MONOSL_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(ignorelist ${PROJECT_SOURCE_DIR}/fuzz/coverage_ignorelist.txt)
  add_compile_options(-fsanitize=fuzzer-no-link "-fsanitize-coverage-ignorelist=${ignorelist}")
  # The build tools do not see the ignorelist as an input: its hash in the
  # flags rebuilds everything when it changes.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ignorelist})
  file(SHA1 ${ignorelist} ignorelist_hash)
  add_compile_definitions(MONOSL_COVERAGE_IGNORELIST_SHA1=${ignorelist_hash})
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(OpenCVModules REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d video videoio)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
# The optional parts (MONOSL_WITH_STATION, _ARAVIS, _POSTGRES, _MQTT, _PYTHON).
include(cmake/monosl_parts.cmake)

include(cmake/monosl_install.cmake)
include(cmake/monosl.cmake)

if(MONOSL_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()

configure_file(src/monosl/core/version.h.in ${CMAKE_BINARY_DIR}/generated/monosl/core/version.h @ONLY)
configure_file(src/monosl/core/build_parts.h.in ${CMAKE_BINARY_DIR}/generated/monosl/core/build_parts.h @ONLY)

add_subdirectory(src/monosl)
add_subdirectory(apps/monosl)
if(MONOSL_HAS_PYTHON)
  add_subdirectory(python)
endif()
if(MONOSL_BENCH)
  add_subdirectory(bench)
endif()
if(MONOSL_FUZZ)
  add_subdirectory(fuzz)
endif()
if(MONOSL_TESTS)
  add_subdirectory(tests)
endif()

monosl_install_project()
include(cmake/monosl_package.cmake)

if(BUILD_SHARED_LIBS)
  set(library_kind "shared")
else()
  set(library_kind "static")
endif()
message(STATUS "monosl ${PROJECT_VERSION}: ${library_kind} libraries, ${CMAKE_BUILD_TYPE}, installing to ${CMAKE_INSTALL_PREFIX}\n"
               "${MONOSL_PARTS_SUMMARY}"
               "  tests ${MONOSL_TESTS}, benchmarks ${MONOSL_BENCH}, fuzzers ${MONOSL_FUZZ}")
