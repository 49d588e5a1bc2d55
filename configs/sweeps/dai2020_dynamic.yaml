# Seed 001's sweep (dai2020.yaml: its planner and baselines, worlds, resolutions, protocol and
# seeds) with a vehicle that pays for flight (vehicles/multirotor/README.md, "With dynamics"):
# a_max 2 m/s^2 (FUEL's), j_max 4 m/s^3, yaw acceleration 1.5 rad/s^2, the paper's v_max 1.5 m/s
# and w_max 0.75 rad/s, a 1 Hz critically damped position loop and gusts of 0.5 m/s^2 per axis
# (2 s correlation). Kinematic against dynamic: docs/results/dai2020.md.
#   mavex sweep configs/sweeps/dai2020_dynamic.yaml --jobs 2 && mavex report runs/dai2020_dynamic
name: dai2020_dynamic
set:
  utilities.entropy.type: sparse_entropy   # used by frontier_entropy, built (and unused) for the others
  vehicle.dynamics:
    max_accel_mps2: 2.0
    max_jerk_mps3: 4.0
    max_yaw_accel_radps2: 1.5
    tracking_frequency_hz: 1.0
    tracking_damping: 1.0
    gust_accel_mps2: 0.5
    gust_time_s: 2.0
axes:
  world:
    apartment_r0.1: {base: ../missions/apartment.yaml, set: {map.resolution_m: 0.1}}
    apartment_r0.4: {base: ../missions/apartment.yaml, set: {map.resolution_m: 0.4}}
    maze_r0.1: {base: ../missions/maze.yaml, set: {map.resolution_m: 0.1}}
    maze_r0.2: {base: ../missions/maze.yaml, set: {map.resolution_m: 0.2}}
  goal_selector.type: [frontier_entropy, nearest_frontier, nbvp]
  seed: [1..10]
