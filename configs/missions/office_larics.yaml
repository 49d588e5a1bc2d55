# Office-like world of seed 000 (Heng et al.): flight at 1 m (band 0.8-1.2 m), 640 x 480 camera,
# run until no frontier is left (cap 1200 s), r = 0.1 m.
seed: 1
world: {name: office_larics}
map: {type: octree, resolution_m: 0.1}
sensor: {type: depth_camera, width_px: 640, height_px: 480, hfov_deg: 90.0, vfov_deg: 60.0, range_m: 5.0, rate_hz: 10.0, threads: 0}
vehicle: {type: multirotor, max_speed_mps: 1.5, max_yaw_rate_radps: 0.75, safety_radius_m: 0.5, body_radius_m: 0.2}
path_planner: {type: rrt_star}
goal_selector: {type: nearest_frontier}
mission: {start: [7.2, -2.6, 1.0, 0.0], max_time_s: 1200.0, sampling_z_m: [0.8, 1.2]}
