# The monosl Python package: the C++ extension _monosl and the Python files,
# laid out under build/python/monosl so that PYTHONPATH=build/python imports it.
# Debian's python3, whose numpy, pytest and pybind11 scripts/install-deps installs
# (not another python3 that happens to come first on the PATH).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

set(package_dir ${CMAKE_BINARY_DIR}/python/monosl)
pybind11_add_module(_monosl
  src/module.cc src/convert.cc src/option_tables.cc src/bind_sensor.cc src/bind_measure.cc src/bind_objects.cc
  src/bind_calibrate.cc src/bind_simulate.cc)
target_link_libraries(_monosl PRIVATE monosl_core monosl_triangulate monosl_stripe monosl_gapflush monosl_surface monosl_slip
  monosl_circles monosl_track monosl_calib monosl_sim monosl_io nlohmann_json::nlohmann_json)
set_target_properties(_monosl PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
monosl_precompile(_monosl HEADERS <pybind11/pybind11.h>)

file(GLOB python_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/monosl/*.py ${CMAKE_CURRENT_SOURCE_DIR}/monosl/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/monosl/py.typed)
foreach(file IN LISTS python_files)
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${package_dir}/${name} COPYONLY)
endforeach()

# Where Debian's python3 finds packages under the install prefix.
set(MONOSL_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "install folder of the monosl Python package, relative to the prefix")
install(DIRECTORY ${package_dir} DESTINATION ${MONOSL_PYTHON_INSTALL_DIR} PATTERN "__pycache__" EXCLUDE)

# Under the sanitizers the extension needs their runtimes loaded before
# python3, which is not built with them; CPython's own allocations at exit
# are not leaks of monosl's, so leak checking is left to the C++ tests.
set(python_test_environment "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "MONOSL_CLI=$<TARGET_FILE:monosl>")
if(MONOSL_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND python_test_environment "LD_PRELOAD=${asan_runtime}:${ubsan_runtime}" "ASAN_OPTIONS=detect_leaks=0")
endif()

if(MONOSL_TESTS)
  math(EXPR timeout "600 * ${MONOSL_TEST_TIME_SCALE}")
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test IN LISTS python_tests)
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python_${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test})
    set_tests_properties(python_${name} PROPERTIES TIMEOUT ${timeout}
      ENVIRONMENT "${python_test_environment}")
  endforeach()
  # Seconds under the sanitizers: the longest start first (see apps/monosl/CMakeLists.txt).
  set_tests_properties(python_test_objects python_test_examples PROPERTIES COST 120)
endif()
