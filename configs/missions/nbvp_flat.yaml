# The nbvplanner demo "flat" in its planner box [-8, 8] x [-8, 8] x [0, 3] (from the world file),
# r = 0.1 m, 90 x 60 deg camera to 5 m, cap 600 s.
seed: 1
world: {name: nbvp_flat}
map: {type: octree, resolution_m: 0.1}
sensor: {type: depth_camera, width_px: 640, height_px: 480, hfov_deg: 90.0, vfov_deg: 60.0, range_m: 5.0, rate_hz: 10.0, threads: 0}
vehicle: {type: multirotor, max_speed_mps: 1.5, max_yaw_rate_radps: 0.75, safety_radius_m: 0.5, body_radius_m: 0.2}
path_planner: {type: rrt_star}
goal_selector: {type: nearest_frontier}
mission: {start: [0.0, 0.0, 1.0, 0.0], max_time_s: 600.0, sampling_z_m: [1.0, 2.0]}
