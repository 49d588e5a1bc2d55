# The default exploration: the seed-001 apartment (DESIGN §8) explored by the seed-001 planner
# (frontier_entropy over the sparse_entropy utility; Table I's parameters are the plugins'
# defaults). `mavex run` with no argument runs this file. Plugin names are the contracts of DESIGN §2.
# The frontier baseline on the same world: configs/missions/apartment.yaml.
seed: 1
world:
  name: apartment
  bounds_m: {min: [-5.0, -10.0, 0.0], max: [5.0, 10.0, 3.0]}
map:
  type: octree
  resolution_m: 0.1
  # Log-odds x 9 (maps/README.md): the same states as the defaults, but known voxels hold little
  # entropy (0.18 bits after one free frame, not 0.97), as in the authors' supereight map.
  log_odds_hit: 7.65
  log_odds_miss: -3.6
  log_odds_min: -18.0
  log_odds_max: 31.5
  threads: 0          # all cores for the per-pixel pass; the map does not depend on it
sensor:
  type: depth_camera
  width_px: 640
  height_px: 480
  hfov_deg: 90.0
  vfov_deg: 60.0
  range_m: 5.0
  rate_hz: 10.0
  threads: 0          # all cores; the image does not depend on it
vehicle:              # kinematic, as the seeds' travel-time model: no `dynamics:` block (see
  type: multirotor    # vehicles/multirotor/README.md for acceleration, jerk, tracking and gusts)
  max_speed_mps: 1.5
  max_yaw_rate_radps: 0.75
  safety_radius_m: 0.5
  body_radius_m: 0.2
path_planner:
  type: rrt_star
utilities:
  entropy:
    type: sparse_entropy   # 36 x 10 rays to the sensor's range, a window of its horizontal FOV
goal_selector:
  type: frontier_entropy
  utility: entropy
  candidates: 20
mission:
  start: [0.0, 0.0, 1.0, 0.0]
  max_time_s: 600.0
  sampling_z_m: [1.2, 2.0]
metrics:
  max_incidence_deg: 60.0
  min_face_pixels: 25
  observable_stride_m: 0.5
  observable_yaws: 16
output:
  dir: runs
