monosl_module(circles
  SOURCES circle_geometry.cc radial_refinement.cc ccda.cc
  HEADERS ccda.h circle.h
  DEPS monosl_core opencv::imgproc
  TEST_DEPS monosl_testing monosl_sim)
