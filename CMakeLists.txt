cmake_minimum_required(VERSION 3.22)
project(monosl VERSION 0.1.0 LANGUAGES CXX)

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
option(MONOSL_PYTHON "Build the Python package (build/python/monosl)" ON)
option(MONOSL_FUZZ "Build the libFuzzer targets in fuzz/ (clang; everything with ASan and UBSan)" OFF)

# Objects already compiled with the same flags (another build folder, a rebuild after a clean) come from ccache.
find_program(MONOSL_CCACHE ccache)
if(MONOSL_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  # What lets ccache reuse objects built with a precompiled header.
  set(CMAKE_CXX_COMPILER_LAUNCHER env CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime ${MONOSL_CCACHE})
endif()

add_compile_options(-Wall -Wextra)
# Every file alike with -pthread (Aravis's flags carry it): a precompiled
# header serves only the files compiled with the flags it was made with.
add_compile_options(-pthread)
if(MONOSL_SANITIZE OR MONOSL_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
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

include(cmake/monosl.cmake)

if(MONOSL_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()

configure_file(src/monosl/core/version.h.in ${CMAKE_BINARY_DIR}/generated/monosl/core/version.h @ONLY)

add_subdirectory(src/monosl)
add_subdirectory(apps/monosl)
if(MONOSL_PYTHON)
  add_subdirectory(python)
endif()
if(MONOSL_BENCH)
  add_subdirectory(bench)
endif()
if(MONOSL_FUZZ)
  add_subdirectory(fuzz)
endif()
