monosl_module(io
  SOURCES overlay.cc stripes_output.cc gapflush_output.cc surface_output.cc slip_output.cc circles_output.cc track_output.cc status_names.cc sensor_output.cc
  HEADERS overlay.h status_names.h sensor_output.h stripes_output.h gapflush_output.h surface_output.h slip_output.h circles_output.h
          track_output.h
  DEPS monosl_core monosl_stripe monosl_gapflush monosl_surface monosl_slip monosl_circles monosl_track opencv::imgcodecs opencv::imgproc nlohmann_json::nlohmann_json)
