# NBVP (goal_selector nbvp) in the seed-001 apartment, protocol of DESIGN §8 at r = 0.2 m: bounds
# (-5, -10, 0)-(5, 10, 3), sampling band 1.2-2.0 m, cap 600 s, 90 x 60 deg camera to 5 m, v_max 1.5 m/s, w_max 0.75 rad/s, R 0.5 m.
# --set map.resolution_m=0.4 (or 0.1, the paper's Table II) for the other resolutions.
seed: 1
world: {name: apartment, bounds_m: {min: [-5.0, -10.0, 0.0], max: [5.0, 10.0, 3.0]}}
map: {type: octree, resolution_m: 0.2}
sensor: {type: depth_camera, width_px: 640, height_px: 480, hfov_deg: 90.0, vfov_deg: 60.0, range_m: 5.0, rate_hz: 10.0, threads: 0}
vehicle: {type: multirotor, max_speed_mps: 1.5, max_yaw_rate_radps: 0.75, safety_radius_m: 0.5, body_radius_m: 0.2}
goal_selector: {type: nbvp}   # the original's parameters: plugins/goal_selectors/nbvp/README.md
mission: {start: [0.0, 0.0, 1.0, 0.0], max_time_s: 600.0, sampling_z_m: [1.2, 2.0]}
