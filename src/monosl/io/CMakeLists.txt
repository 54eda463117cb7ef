monosl_module(io
  SOURCES overlay.cc stripes_output.cc gapflush_output.cc surface_output.cc
  DEPS monosl_core monosl_stripe monosl_gapflush monosl_surface opencv::imgcodecs opencv::imgproc nlohmann_json::nlohmann_json)
