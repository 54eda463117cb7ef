monosl_module(stripe
  SOURCES stripe_types.cc laser_signal.cc statistics.cc line_contrast.cc roi.cc segments.cc centre.cc linking.cc piece_ends.cc pieces.cc chains.cc identity_shapes.cc identity_clusters.cc identity_ranking.cc identity_linking.cc identity_bend.cc line_identity.cc
          extractor.cc exposure_fusion.cc
  HEADERS extractor.h exposure_fusion.h laser_signal.h stripe_types.h
  DEPS monosl_core monosl_triangulate opencv::imgproc
  TEST_DEPS monosl_testing monosl_sim)
