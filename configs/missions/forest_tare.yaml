# The TARE forest (150 x 150 m, trees to 7.7 m) at r = 0.25 m with a 10 m camera, band 1-3 m,
# cap 1200 s: a large outdoor world. At 0.5 m, rays through thin branches clear the voxels that
# hold them and the vehicle grazed trees 3 times (clearance 0.11 m): 0.25 m keeps 0.21 m.
seed: 1
world: {name: forest_tare, bounds_m: {min: [-70.0, -75.0, 0.0], max: [75.0, 75.0, 8.0]}}
map: {type: block, resolution_m: 0.25, clear_invalid_to_max_range: true}  # open sky: no return means free to 10 m
sensor: {type: depth_camera, width_px: 320, height_px: 240, hfov_deg: 90.0, vfov_deg: 60.0, range_m: 10.0, rate_hz: 10.0, threads: 0}
vehicle: {type: multirotor, max_speed_mps: 1.5, max_yaw_rate_radps: 0.75, safety_radius_m: 0.5, body_radius_m: 0.2}
path_planner: {type: rrt_star}
goal_selector: {type: nearest_frontier}
mission: {start: [0.0, 0.0, 1.0, 0.0], max_time_s: 1200.0, sampling_z_m: [1.0, 3.0]}
