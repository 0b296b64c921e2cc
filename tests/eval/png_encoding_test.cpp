// The libpng encoder of the plots: exact pixels in BGR order through a padded stride, decoded by
// OpenCV's independent reader, and libpng's own errors as lcl::Error.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "lcl/core/exceptions.hpp"
#include "png_encoding.hpp"

namespace lcl::eval::detail {
namespace {

TEST(PngEncoding, OpenCvDecodesTheExactPixels) {
  const int width = 37, height = 23;
  const std::size_t stride = 3 * width + 5;  // rows padded, as a cv::Mat ROI's are
  std::vector<unsigned char> pixels(stride * height, 0xEE);
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      unsigned char* px = &pixels[r * stride + 3 * c];
      px[0] = static_cast<unsigned char>(7 * r + c);      // blue
      px[1] = static_cast<unsigned char>(255 - 3 * c);    // green
      px[2] = static_cast<unsigned char>((r * c) % 256);  // red
    }
  }
  const std::vector<unsigned char> png = encodeBgrPng(pixels.data(), width, height, stride, "t");
  const cv::Mat decoded = cv::imdecode(png, cv::IMREAD_COLOR);  // BGR
  ASSERT_EQ(decoded.cols, width);
  ASSERT_EQ(decoded.rows, height);
  int differing = 0;
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      const cv::Vec3b px = decoded.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k) differing += px[k] != pixels[r * stride + 3 * c + k] ? 1 : 0;
    }
  }
  EXPECT_EQ(differing, 0);
}

TEST(PngEncoding, LibpngErrorsAndEmptyImagesAreLclErrors) {
  // libpng refuses widths beyond its limit of a million pixels in png_set_IHDR; its message
  // comes through the longjmp. The row is whole, for a libpng built without that limit.
  const int width = 2000000;
  std::vector<unsigned char> row(3 * static_cast<std::size_t>(width), 0);
  try {
    encodeBgrPng(row.data(), width, 1, row.size(), "plot 'x.png'");
    FAIL() << "no error";
  } catch (const InvalidArgument&) {
    FAIL() << "the size check, not libpng";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("plot 'x.png': PNG encoding failed: ", 0), 0u) << message;
    EXPECT_NE(message.find("Invalid IHDR data (Image width exceeds user limit"), std::string::npos)
        << message;
  }
  EXPECT_THROW(encodeBgrPng(row.data(), 0, 1, row.size(), "t"), InvalidArgument);
}

}  // namespace
}  // namespace lcl::eval::detail
