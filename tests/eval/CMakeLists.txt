# tests of the eval module
lcl_add_test(lcl_eval_tests
  SOURCES
    eval_real_case_test.cpp
    metrics_test.cpp
    plot_test.cpp
  LIBS lcl::eval)
target_include_directories(lcl_eval_tests SYSTEM PRIVATE ${LCL_OPENCV_INCLUDE_DIRS})
target_link_libraries(lcl_eval_tests PRIVATE ${LCL_OPENCV_LIBS})
