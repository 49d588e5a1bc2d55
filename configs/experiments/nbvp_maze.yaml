# NBVP (goal_selector nbvp) in the seed-001 maze, protocol of DESIGN §8 at r = 0.2 m (also 0.1 m: --set
# map.resolution_m=0.1): bounds = the maze's extent, band 1.2-1.8 m, cap 600 s, 115 x 60 deg
# camera to 5 m. Start: a free pose near the centre of the bounds at 1 m, 1.55 m from the nearest
# wall, so that the unknown space the mission marks free around it (2 x 0.5 + 2 voxels: 1.4 m) holds
# no wall. The earlier (0, -5.7) was 0.44 m from the diagonal wall: a metre of it was marked free,
# its frontiers drew goals into it, and a vehicle with dynamics flew there (0.07 m of clearance).
seed: 1
# include_optional: the floor and ceiling slabs of the authors' copy of the maze (semanticeight-ros):
# seed 001 flew a closed volume. Without the ceiling, rays to the open sky return nothing and the
# space above the walls' tops is never cleared (the frontier baseline then stops near 85 %).
world: {name: maze, include_optional: true, bounds_m: {min: [-10.1, -15.8, 0.0], max: [9.9, 4.5, 2.5]}}
map: {type: octree, resolution_m: 0.2}
sensor: {type: depth_camera, width_px: 640, height_px: 480, hfov_deg: 115.0, vfov_deg: 60.0, range_m: 5.0, rate_hz: 10.0, threads: 0}
vehicle: {type: multirotor, max_speed_mps: 1.5, max_yaw_rate_radps: 0.75, safety_radius_m: 0.5, body_radius_m: 0.2}
goal_selector: {type: nbvp}   # the original's parameters: plugins/goal_selectors/nbvp/README.md
mission: {start: [0.5, -4.6, 1.0, 0.0], max_time_s: 600.0, sampling_z_m: [1.2, 1.8]}
