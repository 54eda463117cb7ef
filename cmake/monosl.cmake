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
      gtest_discover_tests(${target}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout})
    endif()
  endif()
endfunction()
