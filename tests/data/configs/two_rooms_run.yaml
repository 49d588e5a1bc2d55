# A closed-loop run small enough for tests: two rooms at 0.2 m, a 64 x 48 camera. R = 0.35 m; the
# planners grow it to 0.2 + 0.87 r = 0.373 m, so the 0.2 m body clears voxel corners (VehicleSpecs).
seed: 5
world: {file: ../worlds/two_rooms.yaml}
map: {type: octree, resolution_m: 0.2}
sensor: {type: depth_camera, width_px: 64, height_px: 48, hfov_deg: 90.0, vfov_deg: 60.0, range_m: 5.0, rate_hz: 5.0}
vehicle: {type: multirotor, max_speed_mps: 1.0, max_yaw_rate_radps: 1.0, safety_radius_m: 0.35, body_radius_m: 0.2}
path_planner: {type: rrt_star, max_iterations: 800}
goal_selector: {type: nearest_frontier}
mission: {start: [-1.5, 0.0, 1.2, 0.0], max_time_s: 120.0, sampling_z_m: [0.8, 1.6]}
metrics: {min_face_pixels: 4}
