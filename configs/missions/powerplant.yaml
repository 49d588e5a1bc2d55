# Seed-001 protocol (DESIGN §8), powerplant at r = 0.2 m inside the semanticeight enclosure
# (optional elements on): bounds (-9, -24, 0)-(24, 7, 26), band 0.7-25 m, cap 1000 s, 115 x 60 deg
# camera to 7 m, v_max 2.5 m/s (the authors' default; the paper also flies 0.7 and 1.5). Start: in
# the open hall east of the centre (the centre itself is inside the plant).
seed: 1
world: {name: powerplant, include_optional: true}
# Log-odds x 9 (maps/README.md): the same states as the defaults, but known voxels hold little
# entropy (0.18 bits after one free frame, not 0.97), as in the authors' supereight map.
map: {type: octree, resolution_m: 0.2, log_odds_hit: 7.65, log_odds_miss: -3.6, log_odds_min: -18.0, log_odds_max: 31.5}
sensor: {type: depth_camera, width_px: 640, height_px: 480, hfov_deg: 115.0, vfov_deg: 60.0, range_m: 7.0, rate_hz: 10.0, threads: 0}
vehicle: {type: multirotor, max_speed_mps: 2.5, max_yaw_rate_radps: 0.75, safety_radius_m: 0.5, body_radius_m: 0.2}
path_planner: {type: rrt_star}
goal_selector: {type: nearest_frontier}
mission: {start: [15.0, -15.0, 1.0, 0.0], max_time_s: 1000.0, sampling_z_m: [0.7, 25.0]}
