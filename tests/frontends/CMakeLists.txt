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
# GCC 12 reports std::function members inside libstdc++'s <regex> as maybe-uninitialized once
# the sanitizers' instrumentation is inlined: off for this file's sanitizer build only.
if(LCL_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(strategy_config_test.cpp PROPERTIES COMPILE_OPTIONS
                              -Wno-maybe-uninitialized)
endif()
