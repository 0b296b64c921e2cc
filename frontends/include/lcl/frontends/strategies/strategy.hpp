#pragma once
/// @file strategy.hpp
/// A strategy = one selector, then a list of filters (each must accept). It decides about
/// frame `newest - delay()` after each new frame, where delay is the largest delay of its
/// parts, and about the remaining frames at the end of the stream (finish()), with windows
/// clipped there. A selected frame without an SCR pose (the localizer gave none, or the SCR
/// file has no pose at that time: SCR often runs at a lower rate than the LiDAR) passes its
/// selection on to the following frames, up to `retry_frames` of them, until one has a pose.
/// A selection beyond the SCR query budget (FrameAccess::scrAffordable) is dropped, or, with
/// `defer_frames` > 0, waits in line until the frames have paid for it, at most that many
/// frames; it is then decided on a step that decides nothing else (the SCR query is made on
/// the past frame, whose scan the caller keeps, and its prior goes on a past pose). While one
/// waits, later selections queue behind it. Meant for sparse strategies: under a dense one
/// the line holds ~defer_frames selections, most of them rejected when they expire.

#include <algorithm>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lcl/frontends/strategies/filters.hpp"
#include "lcl/frontends/strategies/selectors.hpp"

namespace lcl::frontends {

/// What a strategy does with a selected frame that has no SCR pose or is beyond the budget.
struct ScrRetryParams {
  /// A selected frame without an SCR pose passes its selection on to the following frames, up
  /// to this many of them, until one has a pose.
  std::size_t retry_frames = 0;
  /// Frames a selection beyond the query budget waits for it (0: dropped at once).
  std::size_t defer_frames = 0;
};

/// The outcome for one selected frame.
struct StrategyDecision {
  std::size_t frame = 0;
  /// True when every filter accepted the SCR pose; the pose is then in `scr`.
  bool accepted = false;
  /// The SCR pose checked (absent if the localizer gave none for the frame).
  std::optional<ScrMeasurement> scr;
  /// Name of the first filter that rejected it, "no_scr_pose", "query_budget" (the SCR poses
  /// of the frame and of its filters' windows were not affordable, FrameAccess::scrAffordable,
  /// and, if deferred, did not become so in time), or empty if accepted.
  std::string rejected_by;
};

class Strategy {
 public:
  /// Throws InvalidArgument if `selector` or a filter is null.
  Strategy(std::unique_ptr<Selector> selector, std::vector<std::unique_ptr<Filter>> filters,
           ScrRetryParams retry = {});

  /// Frames between the newest one and the one decided.
  std::size_t delay() const { return delay_; }
  /// Call after each new frame: decides frame `newest - delay()` (if not decided yet and it
  /// exists). Returns the decision if that frame was selected, else that of the oldest
  /// deferred selection once affordable or expired, nullopt otherwise.
  std::optional<StrategyDecision> step(FrameAccess& frames);
  /// Frames before `frame` are not decided (none is selected): a strategy that joins a stream
  /// late (a challenger, fusion_pipeline.hpp).
  void startAt(std::size_t frame) { next_frame_ = std::max(next_frame_, frame); }
  /// Call at the end of the stream: decides every frame not decided yet, and the deferred
  /// selections (affordable then, or rejected).
  std::vector<StrategyDecision> finish(FrameAccess& frames);

  const Selector& selector() const { return *selector_; }
  /// "dense+motion_consistency+mahalanobis_gate", for logs.
  std::string name() const;

 private:
  std::optional<StrategyDecision> decide(FrameAccess& frames, std::size_t i);
  /// The SCR pose of selected frame i through the filters (its query affordable).
  StrategyDecision check(FrameAccess& frames, std::size_t i);
  /// The oldest deferred selection, if affordable now or older than defer_frames_ (or at the
  /// end of the stream, `final`).
  std::optional<StrategyDecision> decideDeferred(FrameAccess& frames, bool final);
  /// Whether the SCR poses frame i's filters read around it fit in the query budget.
  bool affordable(const FrameAccess& frames, std::size_t i) const;
  /// The rejection of selected frame i for the query budget.
  static StrategyDecision beyondBudget(std::size_t i);

  std::unique_ptr<Selector> selector_;
  std::vector<std::unique_ptr<Filter>> filters_;
  ScrRetryParams retry_;
  /// A selection waiting for the query budget: the frame to ask, and the frames after it its
  /// selection may still pass to if it has no SCR pose.
  struct Deferred {
    std::size_t frame = 0;
    std::size_t retries_left = 0;
  };
  /// Oldest first.
  std::deque<Deferred> deferred_;
  std::size_t delay_ = 0;
  std::size_t next_frame_ = 0;
  /// Frames still to try after a selected frame without an SCR pose.
  std::size_t retries_left_ = 0;
  /// Largest Filter::scrHalfWindow(): the SCR poses a candidate's check reads around it.
  std::size_t scr_half_window_ = 0;
};

}  // namespace lcl::frontends
