# The third-party headers most of monosl's files include, parsed once
# instead of once per file (MONOSL_PCH). A precompiled header serves only
# files compiled with the same flags, so there is one for the libraries
# (position-independent code) and one per kind of program; the other targets
# of each kind reuse it.
option(MONOSL_PCH "Precompile the third-party headers most files include (faster builds)" ON)
set(MONOSL_PCH_HEADERS <algorithm> <memory> <string> <vector> <opencv2/core.hpp> <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>)

# monosl_precompile(<target> FROM <donor>): reuse the donor's precompiled header.
# monosl_precompile(<target> [HEADERS <header>…]): make one: the shared headers and these.
function(monosl_precompile target)
  cmake_parse_arguments(ARG "" "FROM" "HEADERS" ${ARGN})
  if(NOT MONOSL_PCH)
    return()
  endif()
  if(ARG_FROM)
    target_precompile_headers(${target} REUSE_FROM ${ARG_FROM})
  else()
    target_precompile_headers(${target} PRIVATE ${MONOSL_PCH_HEADERS} ${ARG_HEADERS})
  endif()
endfunction()

# The libraries' and the unit tests' precompiled headers are monosl_core's and monosl_core_tests'.
function(monosl_precompile_library target)
  if(target STREQUAL "monosl_core")
    monosl_precompile(${target})
  else()
    monosl_precompile(${target} FROM monosl_core)
  endif()
endfunction()

# monosl_module(<name> SOURCES <files> [DEPS <targets>])
# Declares the library monosl_<name> from the sources of src/monosl/<name>/
# and, beside it, one test binary monosl_<name>_tests from every *_test.cc in
# that folder, registered with ctest test by test.
function(monosl_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;TEST_DEPS" ${ARGN})
  set(target monosl_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS})
  monosl_precompile_library(${target})
  add_library(monosl::${name} ALIAS ${target})

  if(MONOSL_TESTS)
    file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
    if(test_sources)
      add_executable(${target}_tests ${test_sources})
      target_link_libraries(${target}_tests PRIVATE ${target} ${ARG_TEST_DEPS} GTest::gtest_main)
      if(name STREQUAL "core")
        monosl_precompile(${target}_tests HEADERS <gtest/gtest.h>)
      else()
        monosl_precompile(${target}_tests FROM monosl_core_tests)
      endif()
      target_compile_definitions(${target}_tests PRIVATE
        MONOSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        MONOSL_OPENCV_SAMPLES="/usr/share/doc/opencv-doc/examples/data")
      math(EXPR timeout "300 * ${MONOSL_TEST_TIME_SCALE}")
      gtest_discover_tests(${target}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout})
    endif()
  endif()
endfunction()
