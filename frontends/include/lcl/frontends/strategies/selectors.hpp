#pragma once
/// @file selectors.hpp
/// Selectors choose the candidate frames whose SCR pose may become a prior (paper section 3.2
/// and, beyond the paper, UncertaintySelector). A selector is asked about the frames in order,
/// each once, when `frames.newest() >= i + delay()`; it may keep state (skip counters).

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "lcl/frontends/strategies/frame_access.hpp"

namespace lcl::frontends {

class Selector {
 public:
  virtual ~Selector() = default;
  /// Future frames needed before frame i can be decided.
  virtual std::size_t delay() const = 0;
  /// True if frame i is a candidate. Called once per frame, in increasing order of i.
  virtual bool select(FrameAccess& frames, std::size_t i) = 0;
  virtual std::string name() const = 0;
};

/// Every frame (the localizer runs on all of them).
class DenseSelector final : public Selector {
 public:
  std::size_t delay() const override { return 0; }
  bool select(FrameAccess& frames, std::size_t i) override;
  std::string name() const override { return "dense"; }
};

/// Every N-th frame: 0, N, 2N, ... (paper: N = 100, 500, 1000).
class IntervalSelector final : public Selector {
 public:
  /// Throws InvalidArgument unless interval >= 1.
  explicit IntervalSelector(std::size_t interval);
  std::size_t delay() const override { return 0; }
  bool select(FrameAccess& frames, std::size_t i) override;
  std::string name() const override { return "interval"; }

 private:
  std::size_t interval_;
};

struct TurningSelectorParams {
  /// N of eq. (1): the window spans frames i - h .. i + h, h = floor((N - 1) / 2).
  int keyframe_win_len = 30;
  /// T of eq. (1): threshold on the summed rotation angle over the window (rad).
  double angle_thresh_rad = 1.0;
  /// M: frames skipped after a key frame so one turn gives one key frame.
  int post_turn_skip_frames = 100;
  /// Throws InvalidArgument naming the parameter and value.
  void validate() const;
};

/// Key (turning) frames, paper eq. (1): frame i is a key frame when
/// `sum_{j=i-h}^{i+h} |ΔR_j| > T`, with `|ΔR_j|` the angle of the SLAM rotation from frame
/// j - 1 to j; then the next M frames are skipped. The window is clipped at the stream start;
/// its delay is h.
class TurningSelector final : public Selector {
 public:
  explicit TurningSelector(const TurningSelectorParams& params);
  std::size_t delay() const override;
  bool select(FrameAccess& frames, std::size_t i) override;
  std::string name() const override { return "turning"; }

  /// The sum of eq. (1) at frame i over the frames available (`<= frames.newest()`).
  double windowRotation(const FrameAccess& frames, std::size_t i) const;

 private:
  TurningSelectorParams params_;
  std::size_t half_window_;
  std::optional<std::size_t> last_key_;
};

struct UncertaintySelectorParams {
  /// Query SCR when the RMS position sigma of the frame's marginal exceeds this (m).
  double sigma_budget_m = 0.8;
  /// At least this many frames between two queries, so that a rejected pose (a burst of wrong
  /// SCR output) does not turn into a query on every frame.
  int min_gap_frames = 50;
  /// Throws InvalidArgument naming the parameter and value.
  void validate() const;
};

/// Beyond the paper: query SCR only when the smoother's own marginal says the position is
/// uncertain by more than the budget (positionSigma of the frame's marginal covariance).
class UncertaintySelector final : public Selector {
 public:
  explicit UncertaintySelector(const UncertaintySelectorParams& params);
  std::size_t delay() const override { return 0; }
  bool select(FrameAccess& frames, std::size_t i) override;
  std::string name() const override { return "uncertainty"; }

 private:
  UncertaintySelectorParams params_;
  std::optional<std::size_t> last_selected_;
};

}  // namespace lcl::frontends
