#pragma once
/// @file plot.hpp
/// A top view of trajectories as a PNG, in the style of the paper's Figures 4-8: ground truth,
/// SLAM, SCR positions as dots, the fused trajectory, and highlighted frames (e.g. the selected
/// key frames) as red dots, with equal scaling of both axes, a legend and a scale bar in metres.
///
/// Which plane is "top": by default the two world axes with the largest extent over all layers,
/// the one with the smaller index drawn to the right and the other upwards. For KITTI's camera
/// frame (y down) that is x right, z up: the true top view. For a z-down frame such as NCLT's
/// it is x right, y up, i.e. the map seen from below; set `vertical_axis = 0,
/// horizontal_axis = 1` for a north-up map. Empty layers are not drawn and not in the legend.

#include <string>
#include <vector>

#include "lcl/core/conventions.hpp"
#include "lcl/io/trajectory.hpp"

namespace lcl::eval {

/// Positions (m, world frame) of each layer.
struct PlotLayers {
  std::vector<Vector3> ground_truth;
  std::vector<Vector3> slam;
  std::vector<Vector3> scr_points;
  std::vector<Vector3> fused;
  std::vector<Vector3> highlighted;
  /// Legend text of the highlighted frames.
  std::string highlighted_label = "SCR prior inserted";
};

struct PlotOptions {
  int width_px = 1200;
  int height_px = 1000;
  /// Text at the top; empty for none.
  std::string title;
  /// World axis (0, 1, 2) drawn to the right and upwards; -1 picks them from the extents.
  int horizontal_axis = -1;
  int vertical_axis = -1;

  /// Throws InvalidArgument for sizes below 200 px or bad / equal axes.
  void validate() const;
};

/// The translations of `trajectory`.
std::vector<Vector3> positionsOf(const io::Trajectory& trajectory);

/// Renders `layers` and writes a PNG to `path` (atomically). Throws InvalidArgument if every
/// layer is empty or a position is not finite, lcl::Error if the file cannot be written.
void writeTopViewPlot(const std::string& path, const PlotLayers& layers,
                      const PlotOptions& options = {});

}  // namespace lcl::eval
