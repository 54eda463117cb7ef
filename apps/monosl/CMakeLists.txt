file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)
if(NOT MONOSL_HAS_STATION)
  # `monosl serve` then says in one line that this monosl has no station.
  list(REMOVE_ITEM command_sources ${CMAKE_CURRENT_SOURCE_DIR}/cmd_serve.cc)
  list(APPEND command_sources serve_not_built.cc)
endif()
add_executable(monosl main.cc cli_util.cc frame_stream.cc ${command_sources} ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc)
target_link_libraries(monosl PRIVATE monosl_core monosl_triangulate monosl_sim monosl_stripe monosl_gapflush monosl_surface monosl_calib monosl_slip monosl_circles monosl_track monosl_io monosl_sinks monosl_acquire monosl_testing opencv::imgproc opencv::videoio CLI11::CLI11 nlohmann_json::nlohmann_json)
if(MONOSL_HAS_STATION)
  target_link_libraries(monosl PRIVATE monosl_station)
endif()
# The git commit for `monosl --version`, looked up at every build; the file
# changes (and the program relinks) only when the commit does.
add_custom_target(monosl_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/build_info.cc
          -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc
  COMMENT "The git commit for monosl --version")
add_dependencies(monosl monosl_build_info)

if(MONOSL_TESTS)
  # End-to-end checks of the command line: exit codes and messages.
  add_test(NAME cli_version COMMAND monosl --version)
  add_test(NAME cli_help COMMAND monosl --help)
  add_test(NAME cli_sensor_show_thesis COMMAND monosl sensor show thesis)
  set_tests_properties(cli_sensor_show_thesis PROPERTIES
    PASS_REGULAR_EXPRESSION "2590 × 1942 px.*16.000 mm.*7272.73 px.*5 planes.*172.0 – 268.0 mm")
endif()

if(MONOSL_TESTS)
  add_test(NAME cli_slip_sequence COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_slip.sh $<TARGET_FILE:monosl>)
endif()

if(MONOSL_TESTS)
  add_test(NAME cli_circles COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_circles.sh $<TARGET_FILE:monosl>)
  add_test(NAME cli_track COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_track.sh $<TARGET_FILE:monosl>)
endif()

if(MONOSL_TESTS)
  add_test(NAME cli_measure COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_measure.sh $<TARGET_FILE:monosl>)
  add_test(NAME cli_calibrate COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_calibrate.sh $<TARGET_FILE:monosl>)
  add_test(NAME cli_reliability COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_reliability.sh $<TARGET_FILE:monosl>)
  add_test(NAME cli_inputs COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_inputs.sh $<TARGET_FILE:monosl>)
  add_test(NAME cli_exposures COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_exposures.sh $<TARGET_FILE:monosl>)
  if(MONOSL_HAS_ARAVIS)
    add_test(NAME cli_camera COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_camera.sh $<TARGET_FILE:monosl>)
  endif()
  # --version, and the one line of each command whose part is not built.
  add_test(NAME cli_parts COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_parts.sh $<TARGET_FILE:monosl>)
  # The program's tests whose outcome depends on the optional parts built (`ctest -L parts`; make minimal).
  set_tests_properties(cli_version cli_help cli_parts cli_inputs PROPERTIES LABELS parts)
  add_test(NAME cli_stream COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_stream.sh $<TARGET_FILE:monosl>)
  # The README's demo (`make demo` runs it after the build).
  add_test(NAME demo COMMAND sh -c "bash '${PROJECT_SOURCE_DIR}/scripts/demo' '${CMAKE_BINARY_DIR}' > '${CMAKE_BINARY_DIR}/demo.log' 2>&1 && grep -q 'ok, pass' '${CMAKE_BINARY_DIR}/demo.log'")
endif()

if(MONOSL_TESTS AND MONOSL_HAS_STATION)
  # The measurement station end to end (pytest): the API, access, durability
  # under SIGKILL, MQTT and a headless browser. Each starts and stops its own
  # servers on free ports in a temporary folder.
  set(station_python /usr/bin/python3)
  math(EXPR timeout "600 * ${MONOSL_TEST_TIME_SCALE}")
  file(GLOB station_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/station/test_*.py)
  foreach(test IN LISTS station_tests)
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME cli_${name} COMMAND ${station_python} -m pytest -q -p no:cacheprovider ${test})
    set_tests_properties(cli_${name} PROPERTIES TIMEOUT ${timeout}
      ENVIRONMENT "MONOSL=$<TARGET_FILE:monosl>;MONOSL_TEST_TIME_SCALE=${MONOSL_TEST_TIME_SCALE}")
  endforeach()
endif()

if(MONOSL_TESTS)
  # The scripts' time limits, longer under the sanitizers.
  set_tests_properties(cli_slip_sequence cli_circles cli_track cli_measure cli_calibrate cli_reliability cli_inputs cli_stream cli_parts cli_exposures
    PROPERTIES ENVIRONMENT "MONOSL_TEST_TIME_SCALE=${MONOSL_TEST_TIME_SCALE}")
  # The longest tests start first, so that the cores finish together: ctest
  # orders by COST (seconds under the sanitizers) until it has timings of its own.
  set_tests_properties(cli_calibrate cli_measure PROPERTIES COST 130)
  set_tests_properties(demo PROPERTIES COST 90)
  set_tests_properties(cli_reliability cli_slip_sequence cli_stream PROPERTIES COST 50)
  if(MONOSL_HAS_ARAVIS)
    set_tests_properties(cli_camera PROPERTIES COST 130 ENVIRONMENT "MONOSL_TEST_TIME_SCALE=${MONOSL_TEST_TIME_SCALE}")
  endif()
  if(MONOSL_HAS_STATION)
    set_tests_properties(cli_test_station_api PROPERTIES COST 460)
    set_tests_properties(cli_test_station_mqtt cli_test_station_browser cli_test_station_shared_db cli_test_station_inspections
      cli_test_station_inspection_browser PROPERTIES COST 110)
    set_tests_properties(cli_test_station_durability PROPERTIES COST 50)
  endif()
endif()
