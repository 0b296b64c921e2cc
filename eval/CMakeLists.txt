# OpenCV (core, imgproc) draws the plot and libpng encodes it, in src/plot.cpp and
# src/png_encoding.cpp only, PRIVATE. OpenCV's imgcodecs is left out of the library: it loads
# about 120 more shared libraries (GDAL and its dependencies), some 60 ms at the start of every
# lcl command; only the plot tests, which decode the PNG with it, need it (tests/eval).
# Debian's per-module -dev packages ship the headers and libraries without OpenCVConfig.cmake
# (that comes with libopencv-dev), so fall back to finding the libraries directly.
find_package(PNG REQUIRED)
find_package(OpenCV QUIET COMPONENTS core imgproc)
if(OpenCV_FOUND)
  set(LCL_OPENCV_INCLUDE_DIRS ${OpenCV_INCLUDE_DIRS})
  set(LCL_OPENCV_LIBS opencv_core opencv_imgproc)
else()
  find_path(LCL_OPENCV_INCLUDE_DIRS opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  find_library(LCL_OPENCV_core opencv_core REQUIRED)
  find_library(LCL_OPENCV_imgproc opencv_imgproc REQUIRED)
  set(LCL_OPENCV_LIBS ${LCL_OPENCV_core} ${LCL_OPENCV_imgproc})
endif()
# Visible to tests/eval, which adds imgcodecs to decode the plots.
set(LCL_OPENCV_INCLUDE_DIRS ${LCL_OPENCV_INCLUDE_DIRS} CACHE INTERNAL "")
set(LCL_OPENCV_LIBS ${LCL_OPENCV_LIBS} CACHE INTERNAL "")

lcl_add_module(eval
  SOURCES
    src/alignment.cpp
    src/error_stats.cpp
    src/json.cpp
    src/metrics.cpp
    src/plot.cpp
    src/png_encoding.cpp
    src/relative_error.cpp
  DEPENDS lcl::core lcl::io
  PRIVATE_DEPENDS ${LCL_OPENCV_LIBS} PNG::PNG)
target_include_directories(lcl_eval SYSTEM PRIVATE ${LCL_OPENCV_INCLUDE_DIRS})
