# Seed 000's Table I sweep (heng2015.yaml: the same worlds, planners and seeds) with the vehicle
# of dai2020_dynamic.yaml (vehicles/multirotor/README.md, "With dynamics"): a_max 2 m/s^2, j_max
# 4 m/s^3, yaw acceleration 1.5 rad/s^2, a 1 Hz critically damped position loop, gusts of
# 0.5 m/s^2. Results: docs/results/heng2015.md.
#   mavex sweep configs/sweeps/heng2015_dynamic.yaml --jobs 2 && mavex report runs/heng2015_dynamic
name: heng2015_dynamic
set:
  utilities.gain: {type: lattice_info_gain, fixed_height_m: 1.0}
  utilities.coverage: {type: zbuffer_coverage, fixed_height_m: 1.0}
  utilities.entropy: {type: sparse_entropy}
  vehicle.dynamics: {max_accel_mps2: 2.0, max_jerk_mps3: 4.0, max_yaw_accel_radps2: 1.5, tracking_frequency_hz: 1.0,
                     tracking_damping: 1.0, gust_accel_mps2: 0.5, gust_time_s: 2.0}
axes:
  world:
    apartment_r0.1: {base: ../missions/apartment.yaml, set: {map.resolution_m: 0.1}}
    maze_r0.2: {base: ../missions/maze.yaml, set: {map.resolution_m: 0.2}}
    office_larics: {base: ../missions/heng2015_office_larics.yaml}
  planner:
    variant: {set: {goal_selector: {type: lattice_gain, fixed_height_m: 1.0, utility: gain}, path_planner: {type: lattice_shortest, fixed_height_m: 1.0}}}
    full: {set: {goal_selector: {type: lattice_gain, fixed_height_m: 1.0, utility: gain}, path_planner: {type: lattice_coverage, fixed_height_m: 1.0, utility: coverage}}}
    nearest_frontier: {set: {goal_selector: {type: nearest_frontier}, path_planner: {type: rrt_star}}}
    frontier_entropy: {set: {goal_selector: {type: frontier_entropy, utility: entropy}, path_planner: {type: rrt_star}}}
  seed: [1..10]
