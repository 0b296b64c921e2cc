# Made by `lcl synth` (docs/synth.md). Files: gt.tum (ground truth, world frame),
# slam.tum (odometry frame, first pose identity), scr.tum (world frame + fit).
ground_truth: "../shared/data/kitti/gt/05.txt"
ground_truth_format: auto
times: "../shared/data/kitti/times/05.txt"
frames: {begin: 0, end: 2000, count: 2000}
length_m: 1552.21
slam: {source: real_odometry_rebased, file: "../shared/data/kitti/simple/05.txt", format: auto}
scr: {profile: sgloc, seed: 1, burst_fraction: 0.06, bursts: 22, burst_frames: 120}
yaw_axis_body: [0, 1, 0]
realised_errors:
  scr: {ate_m: 1.95365, median_m: 0.505295, rmse_m: 6.74269, max_m: 48.8546, are_deg: 4.10132, end_point_m: 0.34327}
  scr_outside_bursts: {ate_m: 0.51173, median_m: 0.484036, rmse_m: 0.559882, max_m: 1.3771, are_deg: 3.6595, end_point_m: 0.34327}
  slam_anchored: {ate_m: 1.84651, median_m: 1.27679, rmse_m: 2.41002, max_m: 9.07481, are_deg: 1.21085, end_point_m: 9.07481}
