monosl_module(surface
  SOURCES point_cloud.cc plane_estimate.cc grid_system.cc height_grid.cc landing.cc poses.cc surface_measurement.cc
  HEADERS surface_measurement.h height_grid.h landing.h plane_estimate.h point_cloud.h poses.h
  DEPS monosl_core monosl_triangulate monosl_stripe opencv::imgproc
  TEST_DEPS monosl_testing monosl_sim)
