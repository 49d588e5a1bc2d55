# The lattice_coverage path planner (seed 000 §II-C) with every parameter at its default, the
# marginal utility it weighs states with and the goal selector it serves
# (plugins/planners/lattice_coverage/README.md).
utilities:
  gain: {type: lattice_info_gain}
  coverage: {type: zbuffer_coverage}
goal_selector: {type: lattice_gain, utility: gain}
path_planner:
  type: lattice_coverage
  spacing_m: null
  fixed_height_m: null
  vertical_moves: true
  max_move_angle_deg: null
  shift_voxels: null
  utility: coverage
  kappa: 1.5          # B = kappa l_min (seed 000)
  samples: 120        # N states drawn from the ellipse
  solver: heuristic    # cbc: the MIP with COIN-OR CBC, warm-started by the heuristic
  cbc_max_nodes: 2000
  cbc_time_limit_s: 3.0
  max_states: 1000000
  record_dir: null    # a folder: each instance solved as instance-<n>.json (mavex bench orienteering)
