monosl_module(calib
  SOURCES chessboard.cc calibration_target.cc intrinsics.cc rectangle_target.cc laser_lines.cc laser_refinement.cc laser_calibration.cc
  HEADERS intrinsics.h laser_calibration.h calibration_target.h chessboard.h laser_lines.h rectangle_target.h
  DEPS monosl_core monosl_triangulate monosl_stripe opencv::calib3d opencv::features2d opencv::imgproc Ceres::ceres
  TEST_DEPS monosl_testing monosl_sim monosl_gapflush monosl_surface)
