# tests of the frontends module
lcl_add_test(lcl_frontends_tests
  SOURCES
    anchor_test.cpp
    strategies_test.cpp
    segment_filter_test.cpp
    fusion_pipeline_test.cpp
    recovery_test.cpp
    odometry_bias_test.cpp
    strategy_config_test.cpp
    scr_frames_test.cpp
  LIBS lcl::frontends)
