# Frame sources: image files, folders, videos and live cameras (Aravis:
# GigE Vision and USB3 Vision), behind one interface.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
monosl_module(acquire
  SOURCES frame_source.cc uri.cc aravis_source.cc sim_source.cc
  DEPS monosl_core monosl_sim opencv::videoio opencv::imgcodecs opencv::imgproc PkgConfig::ARAVIS
  TEST_DEPS monosl_testing monosl_gapflush)
