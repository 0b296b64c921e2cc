# lcl fuse: default configuration (every key shown with its default; docs/strategies.md).
# Units: metres, radians, frames. `lcl fuse --strategy/--interval/--anchor/--no-gate` override.
# The keys commented out default differently for the turning strategy (FusionConfig::
# defaultsFor; "dense / turning" below): a key written in a file is used as written, so they are
# left out here to keep each strategy's own defaults.
strategy: dense            # dense | interval | turning | uncertainty | none
scr_retry_frames: 10       # a selected frame without an SCR pose passes to the next ones (0: dropped)
# max_query_fraction: 0    # beyond the paper: SCR asked on at most this fraction of the frames so far, the anchor's samples first (0: no budget; dense 0 / turning 0.005)
# scr_defer_frames: 0      # a selection beyond the budget waits this many frames for it (0: dropped; dense 0 / turning 400)

odometry:                  # BetweenFactor noise per frame, [omega; v] tangent (SiMpLE's)
  rotation_sigma_rad: 0.0015
  translation_sigma_m: 0.01      # sigma = sqrt(translation_sigma_m^2 + (per_m * step)^2)
  translation_sigma_per_m: 0.05  # 5 % of the SLAM step's length
  max_step_m: 10.0               # a larger SLAM step per frame is a SLAM failure (a break):
  max_step_rad: 1.0              # its factor's sigmas become the step, SCR places what follows
  bias_window_frames: 0          # beyond the paper, 0 = off: estimate and remove a constant
  bias_min_prior_fraction: 0.3   # translation bias of the odometry (odometry_bias.hpp)
  bias_smoothing: 0.2

scr_prior:                 # scaled-base covariance s * Σ0 (docs/math/scr_covariance.md)
  base_sigma_rotation_rad: 0.05236   # 3 deg
  base_sigma_translation_m: 1.0
  rmse_ref_m: 0.6
  rmse_power: 2.0
  ratio_power: 2.0
  min_scale: 0.25
  max_scale: 100.0
  kernel: huber            # huber | cauchy | geman_mcclure | tukey | dcs | none
  kernel_parameter: 1.345

anchor:                    # world frame without ground truth (docs/fusion.md)
  mode: estimate           # estimate | gt-first
  # num_samples: 8         # dense 8 / turning 4
  # sample_spacing_frames: 15   # dense 15 / turning 50
  translation_tol_m: 3.0
  rotation_tol_rad: 0.15
  # min_inliers: 4         # dense 4 / turning 3
  first_pose_sigma_rad: 0.001   # gt-first only
  first_pose_sigma_m: 0.001

interval:                  # paper section 3.2 (a)
  interval_frames: 100

turning:                   # paper eq. (1), Table 3 first configuration
  keyframe_win_len: 30
  angle_thresh_rad: 1.0
  post_turn_skip_frames: 100
  refine_window_len: 1     # window_mean over the key frame alone: the paper counts one SCR pose per key frame

uncertainty:               # beyond the paper
  sigma_budget_m: 0.8
  min_gap_frames: 50

motion_consistency:        # paper section 3.1 (dense); window_len is l
  enabled: true
  window_len: 11
  translation_thresh_m: 1.0
  rotation_thresh_rad: 0.1
  bypass_sigma_m: 1.2      # beyond the paper: skip the test when the estimate is this uncertain (0: never)

window_mean:               # paper section 3.3 (interval; turning with its own refine_window_len)
  window_len: 3
  translation_thresh_m: 1.0
  rotation_thresh_rad: 0.1
  uncertainty_scale: 3.0   # thresholds + 3 marginal sigmas (0: the paper's fixed thresholds)

segment:                   # dense: burst rejection, beyond the paper (docs/strategies.md)
  enabled: true
  jump_translation_m: 3.0  # SCR vs SLAM motion between consecutive frames: above is a jump
  jump_rotation_rad: 0.25
  max_link_gap_frames: 5
  release_sigmas: 1.0      # a suspect segment is rejected until 1 marginal sigma covers its jump

gate:                      # chi-square test, 6 dof, against the smoother's marginal
  enabled: true
  quantile: 0.999          # threshold d² = 22.46

retraction:                # re-check of inserted priors, removal by FactorId
  enabled: true
  recheck_after_frames: 30
  quantile: 0.9999

recovery:                  # beyond the paper: a second world-frame hypothesis challenges one
  enabled: true            # that rejected the SCR poses for window_frames (fusion_pipeline.hpp)
  window_frames: 150       # frames without an accepted pose, half of them rejected ones
  decision_frames: 1200    # the challenger wins if it accepts more than
  win_ratio: 3.5           #   win_ratio x the current hypothesis's poses + win_margin
  win_margin: 50           # over these frames; dropped once it trails by win_margin
  adopt_quantile: 0.999    # a winner keeps the replaced one's earlier priors that pass this gate

loops:                     # --loops: LoopClosureFactor weighting (fusion_pipeline.hpp)
  kernel: huber            # convex: closes a true loop after long drift; cauchy all but ignores it
  kernel_parameter: 1.345

smoother:
  relinearize_threshold: 0.1
  relinearize_skip: 10     # relinearize every 10th update (GTSAM's default); 1: every update
  wildfire_threshold: 0.001
