#pragma once
/// @file strategy_config.hpp
/// The fusion configuration: which strategy, its parameters (the paper's names:
/// `keyframe_win_len`, `angle_thresh_rad`, `post_turn_skip_frames`, ...) and the pipeline's
/// noise, anchor and smoother settings; read from YAML (config/*.yaml, docs/strategies.md).
///
/// Strategies, as `lcl fuse --strategy` names them:
///   dense       DenseSelector + SegmentFilter (beyond the paper, `segment.enabled`) +
///               MotionConsistencyFilter (section 3.1)
///   interval    IntervalSelector(N) + WindowMeanFilter (sections 3.2, 3.3)
///   turning     TurningSelector + WindowMeanFilter over the key frame alone (sections 3.2,
///               3.3, Table 3 first column)
///   uncertainty UncertaintySelector (beyond the paper)
///   none        no SCR prior at all (SLAM only, in the world frame of the anchor)
/// each followed by the MahalanobisGate when `gate.enabled` (the default).

#include <optional>
#include <string>

#include "lcl/frontends/fusion_pipeline.hpp"
#include "lcl/frontends/strategies/segment_filter.hpp"

namespace lcl::frontends {

enum class StrategyKind { kDense, kInterval, kTurning, kUncertainty, kNone };

/// "dense", "interval", "turning", "uncertainty", "none".
const char* toString(StrategyKind kind);
/// Inverse of toString; throws InvalidArgument naming the text and the accepted names.
StrategyKind parseStrategyKind(const std::string& name);

struct FusionConfig {
  StrategyKind strategy = StrategyKind::kDense;
  /// A selected frame without an SCR pose passes its selection on to the next frames, up to
  /// this many (strategy.hpp); 0 drops it. 10 frames are 1 s at 10 Hz.
  int scr_retry_frames = 10;
  /// A selection beyond the query budget (`fusion.max_query_fraction`) waits up to this many
  /// frames until the frames have paid for it (strategy.hpp); 0 drops it.
  int scr_defer_frames = 0;
  /// N of the interval selector (frames).
  int interval_frames = 100;
  TurningSelectorParams turning;
  /// The window-mean refinement of a turning key frame looks at this many frames: 1, the key
  /// frame's own SCR pose, is the paper's count (Table 4: 80 key frames on 26,145 frames, "a
  /// mere 0.3 %" of the SCR cost); `window_mean`'s thresholds apply (and its window_len does
  /// not). A window is centred: an even length acts as the odd one below it.
  int turning_refine_window_len = 1;
  UncertaintySelectorParams uncertainty;
  /// Section 3.1 filter, used by `dense` when enabled. window_len is the paper's l.
  bool motion_consistency_enabled = true;
  WindowFilterParams motion_consistency{11, 1.0, 0.1, 0.0, 1.2};
  /// Section 3.3 filter, used by `interval` and (with turning_refine_window_len) `turning`.
  WindowFilterParams window_mean{3, 1.0, 0.1, 3.0};
  /// Burst rejection for `dense` (segment_filter.hpp).
  bool segment_enabled = true;
  SegmentFilterParams segment;
  bool gate_enabled = true;
  MahalanobisGateParams gate;
  FusionParams fusion;

  /// Throws InvalidArgument naming the first bad parameter and its value.
  void validate() const;

  /// The defaults with `strategy = kind`. Turning, whose point is to query SCR rarely, has
  /// its own: a query budget of 0.5 % of the frames (`fusion.max_query_fraction = 0.005`)
  /// whose key frames wait up to 400 frames for it (`scr_defer_frames`), and an anchor of 4
  /// samples 50 frames apart of which 3 must agree, instead of 8 samples 15 apart
  /// (docs/strategies.md, "Turning at 0.5 % of the frames").
  static FusionConfig defaultsFor(StrategyKind kind);
};

/// Reads a YAML file over `FusionConfig::defaultsFor(s)`, s being `strategy` when given (it
/// then replaces the file's `strategy` key) or else the file's `strategy` (dense if absent);
/// keys absent keep their default. Throws ParseError `file:line: ...` for malformed YAML, an
/// unknown section or key, a value of the wrong type or out of range (the message names the
/// key and the value), lcl::Error if the file cannot be read.
FusionConfig loadFusionConfig(const std::string& path,
                              std::optional<StrategyKind> strategy = std::nullopt);

/// The same from YAML text; `source_name` stands for the file name in messages.
FusionConfig parseFusionConfig(const std::string& yaml_text,
                               const std::string& source_name = "<config>",
                               std::optional<StrategyKind> strategy = std::nullopt);

/// The selector and filters that `config.strategy` names (see the file comment).
Strategy makeStrategy(const FusionConfig& config);

/// A pipeline with `config`'s parameters and strategy, the strategy made anew for each
/// hypothesis (RecoveryParams). Throws as the FusionPipeline constructor does.
FusionPipeline makeFusionPipeline(const FusionConfig& config, ScrSource scr_source,
                                  std::optional<SE3> T_world_body_first = std::nullopt);

}  // namespace lcl::frontends
