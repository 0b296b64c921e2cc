// Top-view trajectory plots with OpenCV (the only file of lcl::eval that includes it).
#include "lcl/eval/plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>

#include "lcl/core/exceptions.hpp"
#include "lcl/io/atomic_file.hpp"
#include "png_encoding.hpp"

namespace lcl::eval {
namespace {

enum class Style { kLine, kDots, kBigDots };

struct Layer {
  const std::vector<Vector3>* points;
  const char* label;
  cv::Scalar color;  // BGR
  Style style;
};

constexpr int kMarginLeft = 80, kMarginRight = 30, kMarginTop = 60, kMarginBottom = 70;
const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225), kWhite(255, 255, 255);

// Maps world (horizontal, vertical) coordinates to pixels with one scale for both axes.
struct Viewport {
  double u_min = 0.0, v_min = 0.0, scale_px_per_m = 1.0;
  int left = 0, bottom = 0;
  int axis_u = 0, axis_v = 1;
  cv::Point toPixel(const Vector3& p) const {
    return {left + static_cast<int>(std::lround((p[axis_u] - u_min) * scale_px_per_m)),
            bottom - static_cast<int>(std::lround((p[axis_v] - v_min) * scale_px_per_m))};
  }
};

std::array<int, 2> pickAxes(const Eigen::Vector3d& extent, const PlotOptions& options) {
  if (options.horizontal_axis >= 0) return {options.horizontal_axis, options.vertical_axis};
  std::array<int, 3> order = {0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return extent[a] > extent[b]; });
  return {std::min(order[0], order[1]), std::max(order[0], order[1])};
}

// 1, 2 or 5 times a power of ten, about a fifth of `span_m`.
double niceLength(double span_m) {
  const double target = std::max(span_m / 5.0, 1e-3);
  const double power = std::pow(10.0, std::floor(std::log10(target)));
  for (const double m : {5.0, 2.0, 1.0}) {
    if (m * power <= target) return m * power;
  }
  return power;
}

// Big dots shrink when there are many (a dense run marks most frames), so the lines under them
// stay visible.
int dotRadius(const Layer& layer) {
  if (layer.style == Style::kDots) return 2;
  return layer.points->size() > 300 ? 2 : 6;
}

void drawLayer(cv::Mat& image, const Viewport& view, const Layer& layer) {
  const std::vector<Vector3>& points = *layer.points;
  if (layer.style == Style::kLine) {
    std::vector<cv::Point> polyline;
    polyline.reserve(points.size());
    for (const Vector3& p : points) polyline.push_back(view.toPixel(p));
    cv::polylines(image, polyline, false, layer.color, 2, cv::LINE_AA);
    return;
  }
  const int radius = dotRadius(layer);
  for (const Vector3& p : points) {
    cv::circle(image, view.toPixel(p), radius, layer.color, cv::FILLED, cv::LINE_AA);
  }
}

void drawGridAndScaleBar(cv::Mat& image, const Viewport& view, double grid_m,
                         const PlotOptions& options) {
  const int right = options.width_px - kMarginRight, top = kMarginTop;
  const double step_px = grid_m * view.scale_px_per_m;
  const double u0 = std::ceil(view.u_min / grid_m) * grid_m - view.u_min;
  for (double x = view.left + u0 * view.scale_px_per_m; x <= right; x += step_px) {
    cv::line(image, {static_cast<int>(x), top}, {static_cast<int>(x), view.bottom}, kGrid, 1);
  }
  const double v0 = std::ceil(view.v_min / grid_m) * grid_m - view.v_min;
  for (double y = view.bottom - v0 * view.scale_px_per_m; y >= top; y -= step_px) {
    cv::line(image, {view.left, static_cast<int>(y)}, {right, static_cast<int>(y)}, kGrid, 1);
  }
  cv::rectangle(image, {view.left, top}, {right, view.bottom}, kBlack, 1);
  // Scale bar under the plot area, left.
  const int y = view.bottom + 40, x0 = view.left, x1 = x0 + static_cast<int>(std::lround(step_px));
  cv::line(image, {x0, y}, {x1, y}, kBlack, 3);
  cv::line(image, {x0, y - 8}, {x0, y + 8}, kBlack, 2);
  cv::line(image, {x1, y - 8}, {x1, y + 8}, kBlack, 2);
  char text[64];
  std::snprintf(text, sizeof(text), "%g m (grid)", grid_m);
  cv::putText(image, text, {x1 + 12, y + 7}, cv::FONT_HERSHEY_SIMPLEX, 0.6, kBlack, 1, cv::LINE_AA);
  const char* names[3] = {"x", "y", "z"};
  std::snprintf(text, sizeof(text), "right: %s (m), up: %s (m)", names[view.axis_u],
                names[view.axis_v]);
  cv::putText(image, text, {right - 260, y + 7}, cv::FONT_HERSHEY_SIMPLEX, 0.6, kBlack, 1,
              cv::LINE_AA);
}

constexpr int kLegendRowPx = 28, kLegendWidthPx = 250;

int legendHeight(const std::vector<Layer>& layers) {
  return kLegendRowPx * static_cast<int>(layers.size()) + 12;
}

// The corner of the plot area (top right, top left, bottom right, bottom left) where the legend
// covers the fewest drawn points.
cv::Point legendCorner(const Viewport& view, const std::vector<Layer>& layers,
                       const PlotOptions& options) {
  const int height = legendHeight(layers);
  const int right = options.width_px - kMarginRight - kLegendWidthPx - 10;
  const int left = view.left + 10, top = kMarginTop + 10, bottom = view.bottom - height - 10;
  const std::array<cv::Point, 4> corners = {cv::Point(right, top), cv::Point(left, top),
                                            cv::Point(right, bottom), cv::Point(left, bottom)};
  cv::Point best = corners[0];
  std::size_t fewest = SIZE_MAX;
  for (const cv::Point& corner : corners) {
    const cv::Rect box(corner.x, corner.y, kLegendWidthPx, height);
    std::size_t covered = 0;
    for (const Layer& layer : layers) {
      for (const Vector3& p : *layer.points) covered += box.contains(view.toPixel(p)) ? 1 : 0;
    }
    if (covered < fewest) {
      fewest = covered;
      best = corner;
    }
  }
  return best;
}

void drawLegend(cv::Mat& image, const std::vector<Layer>& layers, cv::Point corner) {
  const int row_px = kLegendRowPx, width = kLegendWidthPx;
  const int x = corner.x, y = corner.y;
  const int height = legendHeight(layers);
  cv::rectangle(image, {x, y}, {x + width, y + height}, kWhite, cv::FILLED);
  cv::rectangle(image, {x, y}, {x + width, y + height}, kBlack, 1);
  for (std::size_t k = 0; k < layers.size(); ++k) {
    const int cy = y + 20 + row_px * static_cast<int>(k);
    if (layers[k].style == Style::kLine) {
      cv::line(image, {x + 12, cy}, {x + 52, cy}, layers[k].color, 3, cv::LINE_AA);
    } else {
      cv::circle(image, {x + 32, cy}, std::max(3, dotRadius(layers[k])), layers[k].color,
                 cv::FILLED, cv::LINE_AA);
    }
    cv::putText(image, layers[k].label, {x + 64, cy + 6}, cv::FONT_HERSHEY_SIMPLEX, 0.6, kBlack, 1,
                cv::LINE_AA);
  }
}

}  // namespace

void PlotOptions::validate() const {
  if (width_px < 200 || height_px < 200) {
    throw InvalidArgument("PlotOptions: image must be at least 200x200 px, got " +
                          std::to_string(width_px) + "x" + std::to_string(height_px));
  }
  const bool automatic = horizontal_axis == -1 && vertical_axis == -1;
  const bool valid = horizontal_axis >= 0 && horizontal_axis < 3 && vertical_axis >= 0 &&
                     vertical_axis < 3 && horizontal_axis != vertical_axis;
  if (!automatic && !valid) {
    throw InvalidArgument("PlotOptions: axes must be two different of 0, 1, 2 (or both -1), got " +
                          std::to_string(horizontal_axis) + " and " +
                          std::to_string(vertical_axis));
  }
}

std::vector<Vector3> positionsOf(const io::Trajectory& trajectory) {
  std::vector<Vector3> positions;
  positions.reserve(trajectory.size());
  for (const io::StampedPose& pose : trajectory)
    positions.push_back(pose.T_world_body.translation());
  return positions;
}

void writeTopViewPlot(const std::string& path, const PlotLayers& layers,
                      const PlotOptions& options) {
  options.validate();
  const std::vector<Layer> all = {
      {&layers.scr_points, "SCR", cv::Scalar(120, 200, 120), Style::kDots},
      {&layers.ground_truth, "ground truth", cv::Scalar(60, 60, 60), Style::kLine},
      {&layers.slam, "SLAM", cv::Scalar(0, 190, 255), Style::kLine},
      {&layers.fused, "fused", cv::Scalar(200, 90, 20), Style::kLine},
      {&layers.highlighted, layers.highlighted_label.c_str(), cv::Scalar(0, 0, 230),
       Style::kBigDots}};
  std::vector<Layer> drawn;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const Layer& layer : all) {
    if (layer.points->empty()) continue;
    drawn.push_back(layer);
    for (const Vector3& p : *layer.points) {
      if (!p.allFinite())
        throw InvalidArgument(std::string("plot: a ") + layer.label + " position is not finite");
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  if (drawn.empty()) throw InvalidArgument("plot: every layer is empty, nothing to draw");

  Viewport view;
  const std::array<int, 2> axes = pickAxes(hi - lo, options);
  view.axis_u = axes[0];
  view.axis_v = axes[1];
  const double span_u = std::max(hi[view.axis_u] - lo[view.axis_u], 1.0);
  const double span_v = std::max(hi[view.axis_v] - lo[view.axis_v], 1.0);
  const int area_w = options.width_px - kMarginLeft - kMarginRight;
  const int area_h = options.height_px - kMarginTop - kMarginBottom;
  // Equal scaling, 5 % padding; the data is centred in the plot area.
  view.scale_px_per_m = 0.9 * std::min(area_w / span_u, area_h / span_v);
  view.u_min = 0.5 * (lo[view.axis_u] + hi[view.axis_u]) - 0.5 * area_w / view.scale_px_per_m;
  view.v_min = 0.5 * (lo[view.axis_v] + hi[view.axis_v]) - 0.5 * area_h / view.scale_px_per_m;
  view.left = kMarginLeft;
  view.bottom = options.height_px - kMarginBottom;

  cv::Mat image(options.height_px, options.width_px, CV_8UC3, kWhite);
  drawGridAndScaleBar(image, view, niceLength(std::max(span_u, span_v)), options);
  // The SCR dots under the lines, the marked frames over them.
  for (const Style style : {Style::kDots, Style::kLine, Style::kBigDots}) {
    for (const Layer& layer : drawn) {
      if (layer.style == style) drawLayer(image, view, layer);
    }
  }
  drawLegend(image, drawn, legendCorner(view, drawn, options));
  if (!options.title.empty()) {
    cv::putText(image, options.title, {kMarginLeft, 38}, cv::FONT_HERSHEY_SIMPLEX, 0.9, kBlack, 2,
                cv::LINE_AA);
  }
  const std::vector<unsigned char> png = detail::encodeBgrPng(image.data, image.cols, image.rows,
                                                              image.step[0], "plot '" + path + "'");
  io::writeFileAtomically(path, [&](std::ostream& os) {
    os.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  });
}

}  // namespace lcl::eval
