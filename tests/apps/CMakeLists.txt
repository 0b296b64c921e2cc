# Runs the `lcl` executable itself: exit codes, stderr, output files.
lcl_add_test(lcl_apps_tests
  SOURCES
    optimize_command_test.cpp
    fuse_command_test.cpp
    eval_command_test.cpp
  LIBS lcl::io lcl::eval)
target_compile_definitions(lcl_apps_tests PRIVATE LCL_CLI_PATH="$<TARGET_FILE:lcl>")
add_dependencies(lcl_apps_tests lcl)
