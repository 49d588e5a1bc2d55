# The rrt_star path planner with every parameter at its default (plugins/planners/rrt_star/README.md).
path_planner:
  type: rrt_star
  max_iterations: 5000
  refine_iterations: 200
  solve_time_s: null
  range_m: null
  goal_bias: 0.05
  unknown_space: blocked
  partial_max_gap_m: 1.5
  simplify: true
  lattice_max_nodes: 100000
  pocket_max_nodes: 20000
  reach_max_nodes: 2000000
  lattice: cubic
  door_search: false
