monosl_module(core
  SOURCES camera.cc laser_fan.cc sensor.cc sensor_file.cc sensor_design.cc sensor_report.cc image_file.cc fitting.cc edge_points.cc
  DEPS opencv::core opencv::imgcodecs Eigen3::Eigen
  TEST_DEPS opencv::calib3d)
