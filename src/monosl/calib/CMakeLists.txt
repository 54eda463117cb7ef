monosl_module(calib
  SOURCES chessboard.cc intrinsics.cc
  DEPS monosl_core monosl_triangulate monosl_stripe opencv::calib3d opencv::imgproc Ceres::ceres
  TEST_DEPS monosl_sim)
