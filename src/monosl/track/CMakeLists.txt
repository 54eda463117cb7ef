monosl_module(track
  SOURCES hue_histogram.cc rim_ellipse.cc tracker.cc
  HEADERS tracker.h hue_histogram.h rim_ellipse.h
  DEPS monosl_core monosl_circles opencv::imgproc
  TEST_DEPS monosl_testing monosl_sim)
