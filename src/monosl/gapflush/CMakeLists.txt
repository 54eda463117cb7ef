monosl_module(gapflush
  SOURCES gapflush_types.cc joint_crossings.cc rounded_edge.cc panel_surfaces.cc consensus.cc gauge.cc
  HEADERS gauge.h gapflush_types.h
  DEPS monosl_core monosl_triangulate monosl_stripe
  TEST_DEPS monosl_testing monosl_sim)
