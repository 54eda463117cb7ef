monosl_module(sim
  SOURCES ray_grid.cc scene.cc tracer.cc renderer.cc stripe_truth.cc scene_parameters.cc specimen.cc
          builtin_scenes.cc scenes_panels.cc scenes_surfaces.cc scenes_calibration.cc scenes_slip.cc
          flat_image.cc flat_scenes.cc
          scene_file.cc simulation_output.cc
  HEADERS builtin_scenes.h flat_scenes.h renderer.h scene.h scene_file.h scene_parameters.h simulation_output.h stripe_truth.h
  DEPS monosl_core opencv::imgproc opencv::imgcodecs nlohmann_json::nlohmann_json yaml-cpp)

if(MONOSL_SANITIZE)
  # UBSan's alignment and null checks on every reference in Eigen's expression
  # templates make the ray tracer twice as slow, and the sanitized test suite
  # renders most of its frames. AddressSanitizer and UBSan's other checks still
  # cover the simulator; the measuring code, and the fuzzers, keep every check.
  target_compile_options(monosl_sim PRIVATE -fno-sanitize=alignment,null)
endif()
