# The monosl Python package: the C++ extension _monosl and the Python files,
# laid out under build/python/monosl so that PYTHONPATH=build/python imports it.
# Python 3 and pybind11 are found in cmake/monosl_parts.cmake (MONOSL_WITH_PYTHON).

set(package_dir ${CMAKE_BINARY_DIR}/python/monosl)
# NO_EXTRAS: without pybind11's link-time optimisation, a serial link of a minute or more that gains
# nothing (the work is done in monosl's libraries); the module is still stripped.
pybind11_add_module(_monosl NO_EXTRAS
  src/module.cc src/convert.cc src/option_tables.cc src/bind_sensor.cc src/bind_measure.cc src/bind_objects.cc
  src/bind_calibrate.cc src/bind_simulate.cc)
if(NOT CMAKE_BUILD_TYPE MATCHES "^(Debug|RelWithDebInfo)$")
  pybind11_strip(_monosl)
endif()
target_link_libraries(_monosl PRIVATE monosl_core monosl_triangulate monosl_stripe monosl_gapflush monosl_surface monosl_slip
  monosl_circles monosl_track monosl_calib monosl_sim monosl_io nlohmann_json::nlohmann_json)
set_target_properties(_monosl PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir} INSTALL_RPATH "${MONOSL_PYTHON_MODULE_RPATH}")
if(NOT BUILD_SHARED_LIBS)
  # The static libraries inside the module (`pip install .`) stay its own.
  target_link_options(_monosl PRIVATE -Wl,--exclude-libs,ALL)
endif()

file(GLOB python_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/monosl/*.py ${CMAKE_CURRENT_SOURCE_DIR}/monosl/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/monosl/py.typed)
foreach(file IN LISTS python_files)
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${package_dir}/${name} COPYONLY)
endforeach()

# Where Debian's python3 finds packages under the install prefix, decided
# when installing (cmake/monosl_install_dirs.cmake), unless given here.
set(MONOSL_PYTHON_PACKAGE_DIR "" CACHE STRING
    "install folder of the Python package, relative to the prefix (empty: lib/python3/dist-packages for /usr, else lib/python3.X/dist-packages)")
install(CODE "
  set(MONOSL_PYTHON_VERSION ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR})
  set(MONOSL_PYTHON_PACKAGE_DIR \"${MONOSL_PYTHON_PACKAGE_DIR}\")
  include(\"${PROJECT_SOURCE_DIR}/cmake/monosl_install_dirs.cmake\")" COMPONENT python)
install(TARGETS _monosl LIBRARY DESTINATION "\${MONOSL_INSTALL_PYTHONDIR}/monosl" COMPONENT python)
install(FILES ${python_files} DESTINATION "\${MONOSL_INSTALL_PYTHONDIR}/monosl" COMPONENT python)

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
