# The Edgar mine (GBPlanner's world: tunnels over 287 x 507 m) at r = 0.5 m with a 10 m camera,
# band 0.5-4 m. The start is inside a tunnel (the bounds' centre is rock). Cap 2800 s: twice the
# tunnels' total length at 1.5 m/s, for the ways back out of dead ends; the length is about
# 2,100 m (the enclosed set's floor, 8,458 m^2, over the tunnels' median width, 4.0 m: the
# narrowest horizontal chord 1 m above each floor face).
# The mesh is open: no ceiling (98.8 % of the flood fill's free voxels see the sky) and open
# entrances, so the plain flood fill is the whole bounding box. It is judged by the enclosed
# set (metrics.explorable: enclosed; 46,497 m^3 at 0.5 m below 4.5 m), and empty pixels clear free space to
# the camera's range, as under any open top (DESIGN §7). The bounds end at 4.5 m, below the
# walls' tops (about 6 m): above them a planner flew over the walls, out of the mine, and
# grazed their tops (frontier_entropy, seed 1: 5 collisions, min clearance 0.04 m, at z 5.8 m).
# The walls have zero thickness and cracks: at 0.5 m a voxel whose centre's ray passed through a
# crack turned free, and planners flew through the wall into the void between the tunnels, out of
# the explorable set (frontier_entropy, seed 1: 1 collision at 312.9 s, 0.076 m, then 89 % of the
# frames outside; frontier_tour 49 %, 9 collisions). conservative_free_space frees a voxel only
# where its centre projects into the image and its whole footprint sees past it (maps/README.md):
# no collision in the 12 runs of configs/sweeps/large_worlds.yaml at 7ab6ee5 (3 at 239956c, before
# the centre had to be in the image). The mesh's tunnel wall has a real 1.07 m hole at
# (127.9, 81.5)-(128.7, 82.2): nearest_frontier seed 2 flies through it into the void (13.7 %).
seed: 1
world: {name: mine_edgar, bounds_m: {min: [-23.07, -27.46, -1.0], max: [501.83, 236.07, 4.5]}}
map: {type: block, resolution_m: 0.5, clear_invalid_to_max_range: true, conservative_free_space: true}
sensor: {type: depth_camera, width_px: 320, height_px: 240, hfov_deg: 90.0, vfov_deg: 60.0, range_m: 10.0, rate_hz: 10.0, threads: 0}
vehicle: {type: multirotor, max_speed_mps: 1.5, max_yaw_rate_radps: 0.75, safety_radius_m: 0.5, body_radius_m: 0.2}
path_planner: {type: rrt_star}
goal_selector: {type: nearest_frontier}
mission: {start: [0.0, 0.0, 1.0, 0.0], max_time_s: 2800.0, sampling_z_m: [0.5, 4.0]}
metrics: {explorable: enclosed}
