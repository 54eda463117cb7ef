monosl_module(surface
  SOURCES point_cloud.cc plane_estimate.cc grid_system.cc height_grid.cc landing.cc poses.cc surface_measurement.cc
  DEPS monosl_core monosl_triangulate monosl_stripe opencv::imgproc
  TEST_DEPS monosl_testing monosl_sim)
