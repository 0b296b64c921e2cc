lcl_add_test(lcl_sim_tests
  SOURCES
    drift_model_test.cpp
    real_trajectories_test.cpp
    scr_error_model_test.cpp
    scr_fit_stats_test.cpp
    synth_command_test.cpp
    trajectory_error_test.cpp
  LIBS lcl::sim lcl::io)
# synth_command_test.cpp runs the `lcl` executable.
target_compile_definitions(lcl_sim_tests PRIVATE LCL_CLI_PATH="$<TARGET_FILE:lcl>")
add_dependencies(lcl_sim_tests lcl)
