#pragma once
// PNG encoding with libpng, so that the plot needs OpenCV's core and imgproc only: its
// imgcodecs module loads about 120 more shared libraries (GDAL and its dependencies), some
// 60 ms at the start of every lcl command.

#include <cstddef>
#include <string>
#include <vector>

namespace lcl::eval::detail {

/// The PNG file of an 8-bit, 3-channel image stored row by row in BGR order (OpenCV's CV_8UC3),
/// `row_stride` bytes from one row to the next. Throws lcl::Error naming `what` and libpng's
/// message if encoding fails.
std::vector<unsigned char> encodeBgrPng(const unsigned char* pixels, int width, int height,
                                        std::size_t row_stride, const std::string& what);

}  // namespace lcl::eval::detail
