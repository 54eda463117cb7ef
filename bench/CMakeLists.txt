# Benchmarks and accuracy studies; not run by ctest. Each prints its figures
# and the command that made them is recorded in docs/benchmarks.md.
function(monosl_bench name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

monosl_bench(bench_simulator monosl_sim)
monosl_bench(bench_stripes monosl_stripe monosl_sim monosl_testing)
monosl_bench(bench_gapflush monosl_gapflush monosl_sim)
monosl_bench(bench_surface monosl_surface monosl_io monosl_sim)
monosl_bench(bench_calibration monosl_calib monosl_gapflush monosl_surface monosl_sim)
monosl_bench(bench_slip monosl_slip monosl_io monosl_sim)
monosl_bench(bench_circles monosl_circles monosl_io monosl_sim monosl_testing opencv::imgcodecs)
monosl_bench(bench_track monosl_track monosl_sim opencv::video)
add_executable(bench_conditions bench_conditions.cc condition_sweep.cc)
target_link_libraries(bench_conditions PRIVATE monosl_gapflush monosl_surface monosl_io monosl_sim)
target_include_directories(bench_conditions PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
