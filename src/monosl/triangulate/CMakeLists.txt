monosl_module(triangulate
  SOURCES triangulate.cc
  DEPS monosl_core)
