monosl_module(triangulate
  SOURCES triangulate.cc
  HEADERS triangulate.h
  DEPS monosl_core)
