monosl_module(sim
  SOURCES ray_grid.cc scene.cc tracer.cc clear_coat.cc renderer.cc stripe_truth.cc scene_parameters.cc specimen.cc
          builtin_scenes.cc scenes_panels.cc scenes_surfaces.cc scenes_calibration.cc scenes_slip.cc
          flat_image.cc flat_scenes.cc
          scene_file.cc simulation_output.cc
  HEADERS builtin_scenes.h flat_scenes.h renderer.h scene.h scene_file.h scene_parameters.h simulation_output.h stripe_truth.h
  DEPS monosl_core opencv::imgproc opencv::imgcodecs nlohmann_json::nlohmann_json yaml-cpp)

if(MONOSL_SANITIZE)
  # The ray tracer is the test suite's own instrument: most sanitized tests
  # render their frames, and instrumented Eigen expression templates make it
  # several times slower. Its rendering files are built optimised and without
  # the sanitizers; the scene file reader (fuzzed), the scene parameters and
  # all of the measuring code keep every check. The release suite still runs
  # the renderer's own tests.
  set_source_files_properties(ray_grid.cc scene.cc tracer.cc clear_coat.cc renderer.cc stripe_truth.cc specimen.cc flat_image.cc
                              PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all;-O2;-Wno-unused-command-line-argument")
endif()
