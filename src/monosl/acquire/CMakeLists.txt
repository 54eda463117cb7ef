# Frame sources: image files, folders, videos and live cameras (Aravis:
# GigE Vision and USB3 Vision), behind one interface. Without Aravis
# (MONOSL_WITH_ARAVIS), a camera says that this monosl has none.
if(MONOSL_HAS_ARAVIS)
  set(camera_source aravis_source.cc)
else()
  set(camera_source aravis_not_built.cc)
endif()
monosl_module(acquire
  SOURCES frame_source.cc uri.cc ${camera_source} sim_source.cc
  HEADERS frame_source.h frame.h stream_runner.h aravis_source.h
  DEPS monosl_core monosl_sim opencv::videoio opencv::imgcodecs opencv::imgproc
  TEST_DEPS monosl_testing monosl_gapflush)
if(MONOSL_HAS_ARAVIS)
  target_link_libraries(monosl_acquire PRIVATE PkgConfig::ARAVIS)
endif()
