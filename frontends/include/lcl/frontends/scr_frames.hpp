#pragma once
/// @file scr_frames.hpp
/// SCR poses read from a file, as the FusionPipeline takes them: one optional measurement per
/// SLAM frame, paired by timestamp (SCR and SLAM outputs often have different frame sets), the
/// fit columns carried over for the covariance model.
///
///     const io::Trajectory slam = io::readTrajectory("slam.tum");
///     const auto scr = frontends::scrByFrame(slam, io::readScrPoses("scr.tum"), {}, "scr.tum");
///     FusionPipeline pipeline = makeFusionPipeline(config, scrSourceOf(scr));
///     for (const io::StampedPose& frame : slam) pipeline.addFrame(frame.T_world_body);

#include <optional>
#include <string>
#include <vector>

#include "lcl/frontends/fusion_pipeline.hpp"
#include "lcl/io/association.hpp"
#include "lcl/io/scr_poses.hpp"
#include "lcl/io/trajectory.hpp"

namespace lcl::frontends {

/// An SCR file's fit columns as the factors take them (no inlier points: the scaled-base
/// covariance model). An inlier ratio of 0 is raised to 1e-3, the smallest the model accepts.
ScrFit toScrFit(const io::ScrFitStats& stats);

/// Frame i of `slam` gets the SCR pose paired with it by time (`association`), or none.
/// Throws lcl::Error naming `scr_source` and both time ranges if no SCR time pairs with a SLAM
/// time (a time base or unit mismatch), unless one of the two is empty.
std::vector<std::optional<ScrMeasurement>> scrByFrame(const io::Trajectory& slam,
                                                      const std::vector<io::ScrObservation>& scr,
                                                      const io::AssociationParams& association = {},
                                                      const std::string& scr_source = "SCR poses");

/// A pipeline's ScrSource answering from `by_frame` (none past its end).
ScrSource scrSourceOf(std::vector<std::optional<ScrMeasurement>> by_frame);

}  // namespace lcl::frontends
