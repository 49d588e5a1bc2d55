# The TARE forest (150 x 150 m, trees to 7.7 m) at r = 0.25 m with a 10 m camera, band 1-3 m,
# cap 1200 s: a large outdoor world. At 0.5 m, rays through thin branches clear the voxels that
# hold them and the vehicle grazed trees 3 times (clearance 0.11 m): 0.25 m keeps 0.21 m.
# At 0.25 m too a branch beside a voxel centre's ray left the voxel free (1800 s, seed 1:
# frontier_entropy 3 collisions, min clearance 0.16 m; frontier_tour 5, 0.10 m); with
# conservative_free_space (maps/README.md) none, 0.30 and 0.36 m, at a price: 39.2 % explored
# against 46.8 %, 24.2 % against 30.7 %. The observable faces are sought from camera positions
# every 2 m, not 0.5 m: over 145 x 150 m the finer grid cost 24 minutes of CPU before the first
# frame (it changes only coverage_observable_fraction).
seed: 1
world: {name: forest_tare, bounds_m: {min: [-70.0, -75.0, 0.0], max: [75.0, 75.0, 8.0]}}
map: {type: block, resolution_m: 0.25, clear_invalid_to_max_range: true, conservative_free_space: true}  # open sky: no return means free to 10 m
sensor: {type: depth_camera, width_px: 320, height_px: 240, hfov_deg: 90.0, vfov_deg: 60.0, range_m: 10.0, rate_hz: 10.0, threads: 0}
vehicle: {type: multirotor, max_speed_mps: 1.5, max_yaw_rate_radps: 0.75, safety_radius_m: 0.5, body_radius_m: 0.2}
path_planner: {type: rrt_star}
goal_selector: {type: nearest_frontier}
mission: {start: [0.0, 0.0, 1.0, 0.0], max_time_s: 1200.0, sampling_z_m: [1.0, 3.0]}
metrics: {observable_stride_m: 2.0}
