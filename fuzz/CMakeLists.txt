# libFuzzer targets for the readers of untrusted input (MONOSL_FUZZ, clang):
# built with AddressSanitizer and UndefinedBehaviorSanitizer, run by
# scripts/fuzz with the seeds in fuzz/seeds/.
function(monosl_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(name STREQUAL "fuzz_sensor_file")
    monosl_precompile(${name})
  else()
    monosl_precompile(${name} FROM fuzz_sensor_file)
  endif()
  list(APPEND MONOSL_FUZZERS ${name})
  set(MONOSL_FUZZERS ${MONOSL_FUZZERS} PARENT_SCOPE)
endfunction()

monosl_fuzzer(fuzz_sensor_file monosl_core)
monosl_fuzzer(fuzz_scene_file monosl_sim)
monosl_fuzzer(fuzz_poses monosl_surface)
monosl_fuzzer(fuzz_parsers monosl_core monosl_acquire)
monosl_fuzzer(fuzz_measure monosl_gapflush monosl_surface)
monosl_fuzzer(fuzz_station monosl_station_input)
add_custom_target(fuzzers DEPENDS ${MONOSL_FUZZERS})
