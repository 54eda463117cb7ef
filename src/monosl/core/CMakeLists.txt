find_package(ZLIB REQUIRED)  # CRC-32, to check PNG chunks before the decoder sees them (image_bytes_check.cc)
monosl_module(core
  SOURCES enum_names.cc statistics.cc geometry.cc number_parsing.cc dark_regions.cc grey_image.cc laser_colour.cc bayer.cc camera.cc laser_fan.cc sensor.cc sensor_file.cc sensor_design.cc sensor_report.cc image_file.cc image_bytes_check.cc file_checks.cc option_check.cc json_parsing.cc structured_text.cc fitting.cc edge_points.cc
  HEADERS bilinear.h enum_names.h error.h sensor.h sensor_file.h sensor_design.h sensor_report.h camera.h laser_fan.h plane.h units.h image_file.h file_checks.h
          bayer.h laser_colour.h statistics.h number_parsing.h json_parsing.h ordered_pipeline.h edge_points.h
          ${CMAKE_BINARY_DIR}/generated/monosl/core/version.h ${CMAKE_BINARY_DIR}/generated/monosl/core/build_parts.h
  DEPS opencv::core opencv::imgproc opencv::imgcodecs Eigen3::Eigen nlohmann_json::nlohmann_json yaml-cpp
  TEST_DEPS opencv::calib3d)
target_link_libraries(monosl_core PRIVATE ZLIB::ZLIB)
