// The top-view plot is written, decodable and of the requested size.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "lcl/core/exceptions.hpp"
#include "lcl/eval/plot.hpp"

namespace lcl::eval {
namespace {

PlotLayers sampleLayers() {
  PlotLayers layers;
  for (int k = 0; k < 400; ++k) {
    const double a = 0.0157 * k;
    layers.ground_truth.emplace_back(100 * std::cos(a), 0.0, 60 * std::sin(a));
    layers.slam.emplace_back(100 * std::cos(a) * (1 + 0.0004 * k), 0.0, 60 * std::sin(a));
    layers.fused.emplace_back(100 * std::cos(a) + 1.0, 0.0, 60 * std::sin(a));
    if (k % 5 == 0)
      layers.scr_points.emplace_back(100 * std::cos(a) + 2 * std::sin(k), 0.0, 60 * std::sin(a));
    if (k % 80 == 0) layers.highlighted.push_back(layers.ground_truth.back());
  }
  return layers;
}

TEST(TopViewPlot, WritesDecodablePngOfTheRequestedSize) {
  const std::string path = ::testing::TempDir() + "lcl_plot_test.png";
  PlotOptions options;
  options.title = "synthetic loop";
  writeTopViewPlot(path, sampleLayers(), options);
  const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 1200);
  EXPECT_EQ(image.rows, 1000);
  // Something other than the white background was drawn, and some red dots.
  int red = 0, non_white = 0;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const cv::Vec3b px = image.at<cv::Vec3b>(r, c);
      if (px != cv::Vec3b(255, 255, 255)) ++non_white;
      if (px[2] > 200 && px[1] < 40 && px[0] < 40) ++red;
    }
  }
  EXPECT_GT(non_white, 5000);
  EXPECT_GT(red, 50);
}

// A drive along the top edge of the plot and down its right edge: the legend goes to the free
// bottom-left corner, not over the line at the top right.
TEST(TopViewPlot, TheLegendTakesACornerFreeOfTheTrajectory) {
  PlotLayers layers;
  for (int k = 0; k <= 500; ++k) layers.fused.emplace_back(k, 0.0, 400.0);
  for (int k = 0; k <= 400; ++k) layers.fused.emplace_back(500.0, 0.0, 400.0 - k);
  const std::string path = ::testing::TempDir() + "lcl_plot_corner.png";
  writeTopViewPlot(path, layers);
  const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  const auto fused_pixels_in = [&](const cv::Rect& box) {
    int n = 0;
    for (int r = box.y; r < box.y + box.height; ++r) {
      for (int c = box.x; c < box.x + box.width; ++c) {
        const cv::Vec3b px = image.at<cv::Vec3b>(r, c);
        if (px[0] > 150 && px[1] < 130 && px[2] < 80) ++n;  // the fused blue (BGR 200, 90, 20)
      }
    }
    return n;
  };
  // Where a one-row legend sat, at the top right of the 1200 px wide plot, right of its sample.
  EXPECT_GT(fused_pixels_in(cv::Rect(1200 - 30 - 250 - 10 + 70, 70, 160, 40)), 200);
}

TEST(TopViewPlot, RejectsEmptyLayersAndBadOptions) {
  const std::string path = ::testing::TempDir() + "lcl_plot_empty.png";
  EXPECT_THROW(writeTopViewPlot(path, PlotLayers{}), InvalidArgument);
  EXPECT_FALSE(std::ifstream(path).good());
  PlotOptions options;
  options.horizontal_axis = 1;
  options.vertical_axis = 1;
  EXPECT_THROW(writeTopViewPlot(path, sampleLayers(), options), InvalidArgument);
  PlotLayers bad;
  bad.slam.emplace_back(std::nan(""), 0, 0);
  EXPECT_THROW(writeTopViewPlot(path, bad), InvalidArgument);
}

}  // namespace
}  // namespace lcl::eval
