monosl_module(slip
  SOURCES laser_line.cc rectangle_outline.cc features.cc face_pose.cc slip_tracker.cc
  HEADERS face_pose.h features.h slip_tracker.h
  DEPS monosl_core monosl_stripe opencv::imgproc Ceres::ceres
  TEST_DEPS monosl_testing monosl_sim)
