monosl_module(sim
  SOURCES ray_grid.cc scene.cc tracer.cc renderer.cc stripe_truth.cc scene_parameters.cc specimen.cc
          builtin_scenes.cc scenes_panels.cc scenes_surfaces.cc scenes_calibration.cc scenes_slip.cc
          flat_image.cc flat_scenes.cc
          scene_file.cc simulation_output.cc
  DEPS monosl_core opencv::imgproc opencv::imgcodecs nlohmann_json::nlohmann_json yaml-cpp)
