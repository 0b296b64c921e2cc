# tests of the eval module
lcl_add_test(lcl_eval_tests
  SOURCES
    eval_real_case_test.cpp
    metrics_test.cpp
    plot_test.cpp
    png_encoding_test.cpp
  LIBS lcl::eval)
# png_encoding_test tests the private encoder of the plots.
target_include_directories(lcl_eval_tests PRIVATE ${PROJECT_SOURCE_DIR}/eval/src)
target_include_directories(lcl_eval_tests SYSTEM PRIVATE ${LCL_OPENCV_INCLUDE_DIRS})
# OpenCV's imgcodecs decodes the plots: an independent reader of what libpng wrote.
if(TARGET opencv_imgcodecs)
  set(LCL_OPENCV_IMGCODECS opencv_imgcodecs)
else()
  find_library(LCL_OPENCV_IMGCODECS opencv_imgcodecs REQUIRED)
endif()
target_link_libraries(lcl_eval_tests PRIVATE ${LCL_OPENCV_LIBS} ${LCL_OPENCV_IMGCODECS})
