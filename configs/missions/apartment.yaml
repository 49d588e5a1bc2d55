# Seed-001 protocol (DESIGN §8), apartment at r = 0.1 m: bounds (-5, -10, 0)-(5, 10, 3), sampling
# band 1.2-2.0 m, cap 600 s, 90 x 60 deg camera to 5 m, v_max 1.5 m/s, w_max 0.75 rad/s, R 0.5 m.
# configs/default.yaml flies the same world with the seed-001 planner. Start: the free centre at 1 m.
seed: 1
world: {name: apartment, bounds_m: {min: [-5.0, -10.0, 0.0], max: [5.0, 10.0, 3.0]}}
# Log-odds x 9 (maps/README.md): the same states as the defaults, but known voxels hold little
# entropy (0.18 bits after one free frame, not 0.97), as in the authors' supereight map.
map: {type: octree, resolution_m: 0.1, log_odds_hit: 7.65, log_odds_miss: -3.6, log_odds_min: -18.0, log_odds_max: 31.5}
sensor: {type: depth_camera, width_px: 640, height_px: 480, hfov_deg: 90.0, vfov_deg: 60.0, range_m: 5.0, rate_hz: 10.0, threads: 0}
vehicle: {type: multirotor, max_speed_mps: 1.5, max_yaw_rate_radps: 0.75, safety_radius_m: 0.5, body_radius_m: 0.2}
path_planner: {type: rrt_star}
goal_selector: {type: nearest_frontier}
mission: {start: [0.0, 0.0, 1.0, 0.0], max_time_s: 600.0, sampling_z_m: [1.2, 2.0]}
