# Seed 000's Table I: frontier (nearest_frontier + rrt_star), the "variant" (lattice_gain +
# lattice_shortest) and the "full" planner (lattice_gain + lattice_coverage), all at a fixed 1 m in
# the lattice planners' case, in office_larics, plus the same three and seed 001's
# frontier_entropy in the apartment and the maze, 10 seeds (120 runs; the variant has no random
# part, so its seeds repeat one trajectory). Results: docs/results/heng2015.md.
# The office clears free space on empty pixels (its open top, DESIGN §7).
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
