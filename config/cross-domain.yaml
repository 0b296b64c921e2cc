# lcl fuse --config config/cross-domain.yaml: an SCR localizer outside its training domain
# (e.g. LightLoc trained on one LiDAR and run on another: over 40 % of the poses wrong, in long
# bursts that agree with each other, and the good poses several times noisier than in-domain).
# Only what differs from config/fusion.yaml; docs/strategies.md has the measurements.
motion_consistency:
  enabled: false   # its fixed sums (1 m, 0.1 rad over 10 neighbours) reject nearly every pose
                   # of a noisier SCR; the segment filter and the gate reject the bursts
scr_prior:
  base_sigma_rotation_rad: 0.2   # rotations err by about 10 deg, correlated over tens of metres
odometry:          # the odometry of the cross-domain cases: SiMpLE on MulRan, not PIN-SLAM
  rotation_sigma_rad: 0.0015     # SiMpLE's per-frame rms on DCC_01: 0.0014 rad per axis
  translation_sigma_m: 0.07      # rms 0.049 / 0.021 / 0.031 m; 0.07 chosen on seeds 1-10
  translation_sigma_per_m: 0     # a constant sigma, as it was tuned
  bias_window_frames: 200        # remove its constant translation bias (odometry_bias.hpp)
smoother:
  relinearize_skip: 1   # corrections of tens of metres after a burst: relinearize every update
