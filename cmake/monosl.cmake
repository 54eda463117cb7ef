# monosl_module(<name> SOURCES <files> [HEADERS <public headers>] [DEPS <targets>])
# Declares the library monosl_<name> from the sources of src/monosl/<name>/
# and, beside it, one test binary monosl_<name>_tests from every *_test.cc in
# that folder, registered with ctest test by test and labelled with the
# module's name (`ctest -L acquire`). A module with public
# HEADERS is installed as monosl::<name> (shared unless BUILD_SHARED_LIBS is
# off, cmake/monosl_install.cmake); one without is a static part of the
# program and the tests.
function(monosl_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;HEADERS;DEPS;TEST_DEPS" ${ARGN})
  set(target monosl_${name})
  if(ARG_HEADERS)
    add_library(${target} ${ARG_SOURCES})
    monosl_install_library(${target} ${name} ${ARG_HEADERS})
  else()
    add_library(${target} STATIC ${ARG_SOURCES})
  endif()
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                             $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS})
  add_library(monosl::${name} ALIAS ${target})

  if(MONOSL_TESTS)
    file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
    if(test_sources)
      add_executable(${target}_tests ${test_sources})
      target_link_libraries(${target}_tests PRIVATE ${target} ${ARG_TEST_DEPS} GTest::gtest_main)
      target_compile_definitions(${target}_tests PRIVATE
        MONOSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        MONOSL_OPENCV_SAMPLES="/usr/share/doc/opencv-doc/examples/data")
      math(EXPR timeout "300 * ${MONOSL_TEST_TIME_SCALE}")
      gtest_discover_tests(${target}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout} LABELS ${name})
    endif()
  endif()
endfunction()
