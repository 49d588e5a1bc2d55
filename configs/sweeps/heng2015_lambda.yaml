# The choice of lattice_gain's lambda (the paper gives no value): U1 = I exp(-lambda l), l the
# flight time in s. The variant on the apartment (0.1 m) and the maze (0.2 m) for four values;
# docs/results/heng2015.md holds the result and the default it chose.
#   mavex sweep configs/sweeps/heng2015_lambda.yaml --jobs 2 && mavex report runs/heng2015_lambda
name: heng2015_lambda
set:
  utilities.gain: {type: lattice_info_gain, fixed_height_m: 1.0}
  goal_selector: {type: lattice_gain, fixed_height_m: 1.0, utility: gain}
  path_planner: {type: lattice_shortest, fixed_height_m: 1.0}
axes:
  world:
    apartment_r0.1: {base: ../missions/apartment.yaml, set: {map.resolution_m: 0.1}}
    maze_r0.2: {base: ../missions/maze.yaml, set: {map.resolution_m: 0.2}}
  goal_selector.lambda_per_s: [0.1, 0.25, 0.5, 1.0]
  seed: [1]
