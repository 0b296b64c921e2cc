# OpenCV (core, imgproc, imgcodecs) is needed by src/plot.cpp only and stays PRIVATE. Debian's
# per-module -dev packages ship the headers and libraries without OpenCVConfig.cmake (that comes
# with libopencv-dev), so fall back to finding the three libraries directly.
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
if(OpenCV_FOUND)
  set(LCL_OPENCV_INCLUDE_DIRS ${OpenCV_INCLUDE_DIRS})
  set(LCL_OPENCV_LIBS opencv_core opencv_imgproc opencv_imgcodecs)
else()
  find_path(LCL_OPENCV_INCLUDE_DIRS opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  set(LCL_OPENCV_LIBS "")
  foreach(component core imgproc imgcodecs)
    find_library(LCL_OPENCV_${component} opencv_${component} REQUIRED)
    list(APPEND LCL_OPENCV_LIBS ${LCL_OPENCV_${component}})
  endforeach()
endif()
# Visible to tests/eval, whose plot test decodes the PNG with OpenCV.
set(LCL_OPENCV_INCLUDE_DIRS ${LCL_OPENCV_INCLUDE_DIRS} CACHE INTERNAL "")
set(LCL_OPENCV_LIBS ${LCL_OPENCV_LIBS} CACHE INTERNAL "")

lcl_add_module(eval
  SOURCES
    src/alignment.cpp
    src/error_stats.cpp
    src/json.cpp
    src/metrics.cpp
    src/plot.cpp
    src/relative_error.cpp
  DEPENDS lcl::core lcl::io
  PRIVATE_DEPENDS ${LCL_OPENCV_LIBS})
target_include_directories(lcl_eval SYSTEM PRIVATE ${LCL_OPENCV_INCLUDE_DIRS})
