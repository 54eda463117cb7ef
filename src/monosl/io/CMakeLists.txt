# The results' forms, one file per module and job: <module>_json.cc (the JSON
# forms), _summary.cc (one line for a person), _overlay.cc (drawn on the
# frame), surface_export.cc (point clouds and grids for other tools); each
# module's are declared in its <module>_output.h.
monosl_module(io
  SOURCES status_names.cc overlay.cc
          stripes_json.cc gapflush_json.cc surface_json.cc slip_json.cc circles_json.cc track_json.cc sensor_output.cc
          gapflush_summary.cc slip_summary.cc track_summary.cc
          stripes_overlay.cc gapflush_overlay.cc slip_overlay.cc circles_overlay.cc track_overlay.cc
          surface_export.cc
  HEADERS overlay.h status_names.h sensor_output.h stripes_output.h gapflush_output.h surface_output.h slip_output.h circles_output.h
          track_output.h
  DEPS monosl_core monosl_stripe monosl_gapflush monosl_surface monosl_slip monosl_circles monosl_track opencv::imgcodecs opencv::imgproc nlohmann_json::nlohmann_json)
