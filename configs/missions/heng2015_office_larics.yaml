# Seed 000 (Heng et al. 2015) protocol in the office-like world: flight at a fixed 1 m, 640 x 480
# camera (90 x 60 deg, 5 m), r = 0.1 m, run until no frontier is left (cap 1200 s). The paper
# gives neither FOV, range, speeds nor lambda; those are the seed-001 values of the other missions
# (DESIGN §8) and lattice_gain's default lambda. The office has no ceiling: an empty pixel clears
# free space to the range (DESIGN §7), else the layer under the open top is never explored.
# The variant (lattice_gain + lattice_shortest); the baselines: --set goal_selector.type=...
seed: 1
world: {name: office_larics}
map: {type: octree, resolution_m: 0.1, clear_invalid_to_max_range: true}
sensor: {type: depth_camera, width_px: 640, height_px: 480, hfov_deg: 90.0, vfov_deg: 60.0, range_m: 5.0, rate_hz: 10.0, threads: 0}
vehicle: {type: multirotor, max_speed_mps: 1.5, max_yaw_rate_radps: 0.75, safety_radius_m: 0.5, body_radius_m: 0.2}
utilities:
  gain: {type: lattice_info_gain, fixed_height_m: 1.0}
path_planner: {type: lattice_shortest, fixed_height_m: 1.0}
goal_selector: {type: lattice_gain, fixed_height_m: 1.0, utility: gain}
mission: {start: [7.2, -2.6, 1.0, 0.0], max_time_s: 1200.0, sampling_z_m: [0.8, 1.2]}
