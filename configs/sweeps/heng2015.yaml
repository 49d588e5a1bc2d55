# Seed 000's Table I: the "full" row (lattice_gain + lattice_coverage at a fixed 1 m) and the
# "variant" row (lattice_gain + lattice_shortest) on the seed worlds and the office, 10 seeds,
# beside nearest_frontier and frontier_entropy on the same worlds
# (their own planner, rrt_star): in the apartment and the maze these are dai2020.yaml's runs of
# seeds 1-5 (the same configs); the office clears free space on empty pixels (its open top, DESIGN §7).
#   mavex sweep configs/sweeps/heng2015.yaml --jobs 2 && mavex report runs/heng2015
name: heng2015
set:
  utilities.gain: {type: lattice_info_gain, fixed_height_m: 1.0}
  utilities.coverage: {type: zbuffer_coverage, fixed_height_m: 1.0}
  utilities.entropy: {type: sparse_entropy}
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
