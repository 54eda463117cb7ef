find_package(ZLIB REQUIRED)  # CRC-32, to check PNG chunks before the decoder sees them (image_bytes_check.cc)
monosl_module(core
  SOURCES statistics.cc geometry.cc number_parsing.cc dark_regions.cc grey_image.cc laser_colour.cc bayer.cc camera.cc laser_fan.cc sensor.cc sensor_file.cc sensor_design.cc sensor_report.cc image_file.cc image_bytes_check.cc file_checks.cc option_check.cc json_parsing.cc structured_text.cc fitting.cc edge_points.cc
  DEPS opencv::core opencv::imgproc opencv::imgcodecs Eigen3::Eigen nlohmann_json::nlohmann_json yaml-cpp ZLIB::ZLIB
  TEST_DEPS opencv::calib3d)
